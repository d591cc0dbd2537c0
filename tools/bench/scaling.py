"""Scaling (only with --scaling): frame time against egg resolution, lights and image size,
for eggscene and the installed peers; and against the number of nodes (`tools.bench.nodes`)."""

from __future__ import annotations

import statistics
import sys

from tools.bench.figures import SCENES, Result, sample_runs, timing_of
from tools.bench.frames import our_frame
from tools.bench.nodes import bench_nodes, format_nodes

SCALING = {  # axis -> (the values, the quick run's values)
    "egg resolution": ((32, 64, 128, 256, 512, 1024), (32, 128)),
    "lights": ((1, 2, 4, 8), (1, 8)),
    "image size": ((256, 512, 1024, 2048), (256, 1024)),
}
SCALING_DEFAULT = {"egg resolution": 128, "lights": 2, "image size": 800}  # two_lights


def bench_scaling(
    quick: bool, pyrender_python: str = sys.executable, moderngl_python: str = sys.executable
) -> list[Result]:
    """Frame time (drawn and read back) of two_lights against one axis at a time, the others
    at two_lights' own (resolution 128, 2 lights, 800 x 800), for eggscene and the peers that
    are installed (each a child process, as in the frames section; not alternated)."""
    import re

    from eggscene.config.loader import load_scene_text
    from eggscene.gl import headless
    from tools import peers

    runs = 3 if quick else 15
    text = (SCENES / "two_lights.yaml").read_text()
    available = {p: py for p, py in (("moderngl", moderngl_python), ("pyrender", pyrender_python))
                 if peers.available(p, py) is None}  # fmt: skip
    results = []
    for axis, (values, quick_values) in SCALING.items():
        for value in quick_values if quick else values:
            point = dict(SCALING_DEFAULT, **{axis: value})
            scene_text = re.sub(r"resolution: \d+", f"resolution: {point['egg resolution']}",
                                peers.with_lights(text, point["lights"]))  # fmt: skip
            scene = load_scene_text(scene_text, name=f"scaling {axis} {value}")
            size = (point["image size"],) * 2
            target = headless.Offscreen(size)
            ours = timing_of(sample_runs(our_frame(scene, target), runs))
            target.close()
            extra: dict = {"axis": axis, "value": value}
            for peer, python in available.items():
                got = peers.run(peer, python, scene, size, runs)
                extra[f"{peer}_ms"] = (statistics.median(got.samples) * 1e3
                                       if not isinstance(got, str) else got)  # fmt: skip
            results.append(Result("scaling", f"{axis} {value}", ours, extra=extra))
    return results + bench_nodes(quick, moderngl_python)


def format_scaling(results: list[Result]) -> str:
    """One table per axis (ms per frame; a peer's column when it ran), then the finding:
    how much the frame grows when the triangles grow 4x (resolution 128 -> 256) against when
    the pixels grow 4x (image 512 -> 1024), from these numbers."""
    rows = [r for r in results if r.section == "scaling" and r.extra.get("axis") in SCALING]
    peer_names = sorted({k[: -len("_ms")] for r in rows for k in r.extra if k.endswith("_ms")})
    lines = []
    by = {}
    for axis in SCALING:
        lines += ["", f"frame time against {axis} (others at two_lights': "
                  + ", ".join(f"{k} {v}" for k, v in SCALING_DEFAULT.items() if k != axis) + ")",
                  "| " + " | ".join([axis, "eggscene", *peer_names]) + " |",
                  "|" + "---|" * (2 + len(peer_names))]  # fmt: skip
        for r in rows:
            if r.extra["axis"] != axis:
                continue
            by[axis, r.extra["value"]] = r.timing.median
            cells = [f"{r.timing.median * 1e3:.2f} ms"]
            for peer in peer_names:
                got = r.extra.get(f"{peer}_ms")
                cells.append(f"{got:.2f} ms" if isinstance(got, float) else "skipped")
            lines.append(f"| {r.extra['value']} | " + " | ".join(cells) + " |")

    def growth(axis: str, low: int, high: int) -> float | None:
        if (axis, low) in by and (axis, high) in by:
            return by[axis, high] / by[axis, low]
        return None

    triangles = growth("egg resolution", 128, 256) or growth("egg resolution", 32, 128)
    pixels = growth("image size", 512, 1024) or growth("image size", 256, 1024)
    if triangles is not None and pixels is not None:
        verdict = "triangle" if triangles > pixels else "pixel"
        lines += ["", f"finding: 4x the triangles costs {triangles:.2f}x the frame, 4x the pixels "
                  f"{pixels:.2f}x (16x for the quick run's 256 -> 1024): the default scene is "
                  f"{verdict}-limited"]  # fmt: skip
    return "\n".join(lines) + format_nodes(results)
