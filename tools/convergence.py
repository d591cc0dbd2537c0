"""Image error against frame time for the renderer, over egg resolutions and shading modes.

    python -m tools.convergence scenes/two_lights.yaml
    python -m tools.convergence scenes/egg_yellow.yaml --size 256 --plot docs/numerics/conv.png

For each egg resolution (8 ... 1024) and shading mode (phong, gouraud, flat), the scene is
drawn headless (RGBA8) and compared with a high-resolution float64 reference of the same scene
(`eggscene.cpu.reference`, per-fragment shading of a `--reference-resolution` egg built in
float64: the limit every mode converges to). The error is in levels of 255, mean and max over
the pixels covered in both images, and max over the interior ones (away from silhouettes,
where a coarse polygon's outline differs from the smooth one by design). Beside it: the frame
time (draw and read back, minimum of repeats after a warm-up).

The recommendation is the smallest resolution at which the scene's own shading mode is within
the GPU-vs-reference tolerance of the limit image (mean <= `MEAN_LEVELS`, interior max <=
`MAX_LEVELS`): finer meshes cost frame time and memory and change no pixel by more than that.

When none does, nothing is recommended (the JSON's "recommended" is null, and "best" is the
row of smallest mean error, which does not qualify).

Exit status: 0, or 1 when no resolution reaches the tolerance (mean and interior max); 2 on a
usage error.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eggscene.config.loader import load_scene
from eggscene.cpu import reference
from eggscene.geometry import egg
from eggscene.gl import headless
from eggscene.scene import Node, Scene
from eggscene.scene.options import SHADINGS
from tools import _report

RESOLUTIONS = (8, 16, 32, 64, 128, 256, 512, 1024)
MEAN_LEVELS = 0.5
MAX_LEVELS = 2.0


@dataclass
class Row:
    """One (resolution, shading): the error against the reference and the frame time."""

    resolution: int
    shading: str
    mean: float
    max: float
    interior_max: float
    covered: int
    frame_ms: float
    triangles: int


def with_egg(scene: Scene, resolution: int | None = None, shading: str | None = None) -> Scene:
    """`scene` with every egg at `resolution` and the lighting's shading mode `shading`."""

    def node(n: Node) -> Node:
        shape = n.shape
        if shape is not None and shape.kind == "egg" and resolution is not None:
            shape = dataclasses.replace(shape, resolution=resolution)
        return dataclasses.replace(n, shape=shape, children=tuple(node(c) for c in n.children))

    lighting = scene.lighting
    if shading is not None:
        lighting = dataclasses.replace(lighting, shading=shading)
    return dataclasses.replace(
        scene, objects=tuple(node(n) for n in scene.objects), lighting=lighting
    )


def frame_ms(scene: Scene, size: tuple[int, int], repeats: int) -> float:
    """Milliseconds to draw `scene` and read it back: the minimum of `repeats`, after a
    warm-up frame that builds and uploads the meshes."""
    headless.render(scene, size)
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        headless.render(scene, size)
        best = min(best, time.perf_counter() - start)
    return best * 1e3


def sweep(
    scene: Scene,
    size: tuple[int, int],
    resolutions: Sequence[int] = RESOLUTIONS,
    shadings: Sequence[str] = SHADINGS,
    reference_resolution: int = 2048,
    repeats: int = 5,
    progress: _report.Progress | None = None,
) -> list[Row]:
    """Every (resolution, shading) row against one float64 reference of `scene`."""
    limit = with_egg(scene, reference_resolution, "phong")
    if progress:
        progress.step(f"reference, egg {reference_resolution}, float64")
    truth = reference.render_frame(limit, size, mesh_dtype=np.float64)
    rows = []
    for resolution in resolutions:
        coarse = with_egg(scene, resolution)
        # The coarse mesh's own coverage and interior: its outline is a polygon's.
        frame = reference.render_frame(coarse, size)
        covered = truth.covered & frame.covered
        interior = truth.interior & frame.interior
        triangles = sum(
            egg.mesh(resolution).triangle_count
            for item in coarse.draw_items()
            if item.node.shape.kind == "egg"
        )
        for shading in shadings:
            if progress:
                progress.step(f"egg {resolution}, {shading}")
            drawn = with_egg(coarse, shading=shading)
            picture = headless.render(drawn, size).astype(np.float64)
            error = np.abs(picture - truth.color * 255).max(axis=-1)  # worst channel
            rows.append(
                Row(
                    resolution,
                    shading,
                    mean=float(error[covered].mean()) if covered.any() else float("nan"),
                    max=float(error[covered].max()) if covered.any() else float("nan"),
                    interior_max=float(error[interior].max()) if interior.any() else float("nan"),
                    covered=int(covered.sum()),
                    frame_ms=frame_ms(drawn, size, repeats),
                    triangles=triangles,
                )
            )
    return rows


def qualifies(row: Row) -> bool:
    """Whether `row` is within the GPU-vs-reference tolerance of the limit image: mean <=
    `MEAN_LEVELS` and interior max <= `MAX_LEVELS` (a NaN, nothing covered, is not)."""
    return row.mean <= MEAN_LEVELS and row.interior_max <= MAX_LEVELS


def best(rows: Sequence[Row], shading: str) -> Row | None:
    """The row of `shading` with the smallest mean error, whether or not it qualifies."""
    mine = [r for r in rows if r.shading == shading and not np.isnan(r.mean)]
    return min(mine, key=lambda r: (r.mean, r.resolution)) if mine else None


def recommend(rows: Sequence[Row], shading: str) -> tuple[Row | None, str]:
    """The smallest resolution of `shading` within tolerance of the limit (None when no
    resolution is), and why."""
    mine = sorted((r for r in rows if r.shading == shading), key=lambda r: r.resolution)
    for row in mine:
        if qualifies(row):
            finer = [r for r in mine if r.resolution > row.resolution]
            gain = (
                f"; going to {finer[-1].resolution} changes the mean by "
                f"{row.mean - finer[-1].mean:+.2f} levels and costs "
                f"{finer[-1].frame_ms / row.frame_ms:.1f}x the frame time"
                if finer
                else ""
            )
            return row, (
                f"resolution {row.resolution} is the smallest whose {shading}-shaded image is "
                f"within {MEAN_LEVELS} levels mean and {MAX_LEVELS} levels max (interior) of "
                f"the float64 limit image ({row.mean:.2f} / {row.interior_max:.2f}), at "
                f"{row.frame_ms:.2f} ms a frame{gain}"
            )
    closest = best(rows, shading)
    why = (
        f"none: no resolution of {shading} is within {MEAN_LEVELS} levels mean and "
        f"{MAX_LEVELS} levels max (interior) of the float64 limit image"
    )
    if closest is not None:
        why += (
            f"; the best, {closest.resolution}, is at {closest.mean:.2f} / "
            f"{closest.interior_max:.2f}"
        )
    return None, why


def plot(rows: Sequence[Row], path: str, title: str, recommended: Row | None = None) -> None:
    """Error against resolution, and error against frame time, one colour per shading mode;
    the tolerance lines, and the `recommended` row ringed."""
    plt = _report.pyplot()
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    fig, (ax_r, ax_t) = plt.subplots(1, 2, figsize=(12, 5.2))
    for i, shading in enumerate(dict.fromkeys(r.shading for r in rows)):
        sel = sorted((r for r in rows if r.shading == shading), key=lambda r: r.resolution)
        res = [r.resolution for r in sel]
        color = f"C{i}"
        ax_r.loglog(res, [r.mean for r in sel], "-o", color=color, label=f"{shading}: mean")
        ax_r.loglog(res, [r.interior_max for r in sel], "--", color=color,
                    label=f"{shading}: max (interior)")  # fmt: skip
        ax_t.loglog([r.frame_ms for r in sel], [r.mean for r in sel], "-o", color=color)
        for r in sel:
            ax_t.annotate(f"N={r.resolution}", (r.frame_ms, r.mean), fontsize=7,
                          xytext=(3, 3), textcoords="offset points", color=color)  # fmt: skip
    ax_r.axhline(MEAN_LEVELS, color="k", lw=0.8, ls=":",
                 label=f"tolerance: mean {MEAN_LEVELS:g} levels")  # fmt: skip
    ax_r.axhline(MAX_LEVELS, color="k", lw=0.8, ls="-.",
                 label=f"tolerance: max (interior) {MAX_LEVELS:g} levels")  # fmt: skip
    ax_t.axhline(MEAN_LEVELS, color="k", lw=0.8, ls=":")
    if recommended is not None:
        ring = {"marker": "o", "ms": 13, "mfc": "none", "mec": "k", "mew": 1.5, "ls": "none"}
        label = f"recommended: N = {recommended.resolution} ({recommended.shading})"
        ax_r.plot([recommended.resolution], [recommended.mean], **ring, label=label)
        ax_t.plot([recommended.frame_ms], [recommended.mean], **ring)
    resolutions = sorted({r.resolution for r in rows})
    ax_r.xaxis.set_major_locator(FixedLocator(resolutions))
    ax_r.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    ax_r.xaxis.set_minor_formatter(NullFormatter())
    times = [r.frame_ms for r in rows if r.frame_ms > 0]
    plain = FuncFormatter(lambda x, _: f"{x:g}")
    ax_t.xaxis.set_major_formatter(plain)
    # Within a decade or so there is no major tick to read: label 2x and 5x as well.
    narrow = bool(times) and max(times) / min(times) < 30
    ax_t.xaxis.set_minor_formatter(
        FuncFormatter(lambda x, _: f"{x:g}" if narrow and _leading_digit(x) in (2, 5) else "")
    )
    for ax in (ax_r, ax_t):
        ax.grid(True, which="major", alpha=0.3)
    ax_r.set(xlabel="egg resolution N", ylabel="error vs float64 limit (levels of 255)",
             title="error against resolution")  # fmt: skip
    ax_t.set(
        xlabel="frame time (ms, draw + read back, min of repeats)",
        ylabel="mean error (levels of 255)",
        title="mean error against frame time (colours as left)",
    )
    ax_r.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.5)
    fig.suptitle(title)
    _report.save_figure(fig, path)


def _leading_digit(x: float) -> int:
    return int(round(x / 10 ** np.floor(np.log10(x)))) if x > 0 else 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m tools.convergence",
        description="Image error (levels of 255) against a float64 high-resolution reference, "
        "and frame time, for a sweep of egg resolutions and the shading modes.",
    )
    p.add_argument("scene", help="a scene file with at least one egg")
    p.add_argument("--size", type=int, default=256, help="image width and height (default 256)")
    p.add_argument("--resolutions", type=int, nargs="+", default=list(RESOLUTIONS))
    p.add_argument("--shadings", nargs="+", choices=SHADINGS, default=list(SHADINGS))
    p.add_argument("--reference-resolution", type=int, default=2048, metavar="N",
                   help="egg resolution of the float64 reference (default 2048)")  # fmt: skip
    p.add_argument("--repeats", type=int, default=5, help="timed frames per row (default 5)")
    _report.add_output_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the sweep, print the table and the recommendation (or JSON), draw the plot."""
    p = parser()
    args = p.parse_args(argv)
    _report.check_plot_available(args, p)
    try:
        scene = load_scene(args.scene)
    except Exception as error:  # SceneError lists every problem with its place
        print(error, file=sys.stderr)
        return 2
    if not any(item.node.shape.kind == "egg" for item in scene.draw_items()):
        p.error(f"{args.scene} draws no egg: nothing to sweep")
    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        print(f"tools.convergence: {error}", file=sys.stderr)
        return 1
    size = (args.size, args.size)
    progress = _report.Progress(
        "convergence", 1 + len(args.resolutions) * len(args.shadings), quiet=args.quiet
    )
    rows = sweep(scene, size, args.resolutions, args.shadings, args.reference_resolution,
                 args.repeats, progress)  # fmt: skip
    progress.done()
    chosen, reason = recommend(rows, scene.lighting.shading)
    closest = None if chosen else best(rows, scene.lighting.shading)
    if args.json is not None:
        _report.write_json(
            {
                "tool": "convergence",
                "scene": args.scene,
                "size": size,
                "reference_resolution": args.reference_resolution,
                "rows": [r.__dict__ for r in rows],
                "recommended": chosen.resolution if chosen else None,
                # Only when nothing is recommended: the closest row, which does not qualify.
                "best": closest.__dict__ if closest else None,
                "reason": reason,
            },
            args.json,
        )
    if args.json != "-":
        print(f"{args.scene}: {size[0]}x{size[1]}, reference egg "
              f"{args.reference_resolution} in float64 (levels of 255)")  # fmt: skip
        print(_report.table(
            ["resolution", "shading", "triangles", "mean", "max", "max interior", "frame ms"],
            [[r.resolution, r.shading, r.triangles, r.mean, r.max, r.interior_max, r.frame_ms]
             for r in rows],
        ))  # fmt: skip
        print(f"\nRecommended: {reason}.")
    if args.plot:
        plot(rows, args.plot, f"{args.scene}, {size[0]}x{size[1]}: image error against the "
             f"float64 limit (egg {args.reference_resolution})", chosen)  # fmt: skip
    return 0 if chosen is not None and qualifies(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
