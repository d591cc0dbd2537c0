"""The NaN guards' cost: the shipped and the WIDE_RANGE program against the unguarded
formula in the same renderer, alternating frame by frame."""

from __future__ import annotations

import time

from tools.bench.figures import ROOT, SCENES, Result, timing_of
from tools.bench.frames import FRAME_SIZE, LIGHT_COUNTS


def bench_guards(quick: bool) -> list[Result]:
    """What eggscene's NaN guards cost a frame: the shipped program, and the same scene's
    WIDE_RANGE program (every product capped, every distance scaled), each against the
    unguarded formula (tools/peers/unguarded_lighting.glsl, the moderngl peer's) drawn by
    the same renderer into the same target, the three alternating frame by frame, at 1, 2,
    4 and 8 lights (two_lights, 800 x 800, drawn and read back)."""
    from eggscene.config.loader import load_scene_text
    from eggscene.gl import headless
    from eggscene.gl.renderer import Renderer
    from tools import peers

    frames = 20 if quick else 300
    unguarded = {"lighting": (ROOT / "tools" / "peers" / "unguarded_lighting.glsl").read_text()}
    text = (SCENES / "two_lights.yaml").read_text()
    target = headless.Offscreen(FRAME_SIZE)
    results = []
    for count in LIGHT_COUNTS if not quick else (1, 8):
        scene = load_scene_text(peers.with_lights(text, count), name=f"guards, {count} lights")
        wide = Renderer(scene, wide=True)
        renderers = {"plain": Renderer(scene), "wide": wide,
                     "unguarded": Renderer(scene, chunks=unguarded)}  # fmt: skip
        assert not renderers["plain"].key.wide_range and wide.key.wide_range
        samples: dict[str, list[float]] = {name: [] for name in renderers}
        for i in range(frames + 3):
            for name, renderer in renderers.items():
                start = time.perf_counter()
                target.draw(renderer)
                target.read()
                if i >= 3:  # the first frames compile and warm up
                    samples[name].append(time.perf_counter() - start)
        baseline = timing_of(samples["unguarded"])
        against = "the unguarded formula, same renderer, alternating"
        label = f"two_lights, {count} light{'s' if count > 1 else ''}"
        results += [
            Result("guards", f"{label}: shipped program vs unguarded",
                   timing_of(samples["plain"]), against, baseline),
            Result("guards", f"{label}: WIDE_RANGE program vs unguarded",
                   timing_of(samples["wide"]), against, baseline),
        ]  # fmt: skip
        for renderer in renderers.values():
            renderer.delete()
    target.close()
    return results
