"""Check the analytic normals against numerical ones from positions alone: a work-precision study.

    python -m tools.normals                      # egg and teapot, float64 and float32
    python -m tools.normals --full               # every (method, h, dtype) row, not just the best
    python -m tools.normals --json out.json --plot docs/numerics/work_precision.png
    python -m tools.normals SCENE [--plot errors.png]   # every object of a scene: the
                                                        # installed `eggscene normals SCENE`

For each surface and dtype, on a sample of points (random interior points; the stiff places:
the egg's poles u = 0, 1/2, 1 and points 1e-k away, k = 1..15, and its seam v = 0 / 1; the
teapot's degenerate patch corners and points 1e-k away from them), the normal N = r_u x r_v
from numerical partial derivatives (`tools.numerics.METHODS`, each over a sweep of steps h)
and the analytic normal (`egg.normal`, `teapot.evaluate`) are compared with the exact normal
(mpmath, 50 digits). Each row reports the median and maximum angle to it, the surface
evaluations per normal and the run time per point (the minimum over repeats, after a warm-up,
of one vectorised call over the whole sample, divided by its size).

In float32 the teapot is evaluated from its control nets rounded to float32
(`teapot.evaluate(..., dtype=float32)`), and measured against the exact
normal of the float64 nets, so the nets' rounding counts: what a float32 evaluation would
deliver. (The meshes the renderer draws are built in float64 and rounded to float32, which
is within half an ulp of the float64 row.)

Numerical normals are oriented to the exact normal's side before measuring (positions alone do
not say which side is out); the analytic normals are taken as they are, so an inward one is a
failure. NaN, zero-length and inward normals are failures. At a pole r_u x r_v is zero, so a
normal from numerical partials has no direction there: those points are counted apart
("poles") and left out of the numerical rows, not called failures.

Exit status: 0 when every analytic normal is within its tolerance (`TOLERANCE_ULPS`) and
none fails; 1 otherwise; 2 on a usage error.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from tools import _report, numerics
from tools.normals_study import (
    FLOAT32_REAL_H_MIN,
    TOLERANCE_ULPS,
    Row,
    best_rows,
    egg_sample,
    step_count,
    study,
    teapot_sample,
    verdicts,
)

HEADERS = (
    "surface",
    "dtype",
    "method",
    "h",
    "evals",
    "points",
    "poles",
    "failed",
    "median rad",
    "max rad",
    "ns/point",
    "worst at",
)


def _cells(row: Row) -> list[object]:
    return [
        row.surface,
        row.dtype,
        row.method,
        row.h,
        row.evaluations,
        row.points,
        row.poles,
        row.failed,
        row.median,
        row.max,
        row.time_per_point * 1e9,
        row.worst_at,
    ]


def plot(rows: Sequence[Row], path: str) -> None:
    """Error against h and the work-precision diagram (error against time per point)."""
    plt = _report.pyplot()
    colors = dict(
        zip(list(numerics.METHODS) + ["analytic"], ["C0", "C1", "C2", "C3", "C4", "k"], strict=True)
    )
    surfaces = list(dict.fromkeys(r.surface for r in rows))
    fig, axes = plt.subplots(len(surfaces), 2, figsize=(13, 5.2 * len(surfaces)), squeeze=False)
    floor = 1e-18  # where exact zeros are drawn, below every measured error

    for line, surface in enumerate(surfaces):
        ax_h, ax_t = axes[line]
        for dtype, style, fill in (("float64", "-", True), ("float32", "--", False)):
            sel = [r for r in rows if r.surface == surface and r.dtype == dtype]
            if not sel:
                continue
            floors_t, floors_e = [], []
            for method in numerics.METHODS:
                pts = [r for r in sel if r.method == method and not np.isnan(r.median)]
                if not pts:
                    continue
                color = colors[method]
                med = [max(r.median, floor) for r in pts]
                ax_h.loglog(
                    [r.h for r in pts],
                    med,
                    style,
                    marker="o",
                    ms=3,
                    color=color,
                    label=f"{method} {dtype}",
                )
                # The cost of a method does not depend on h: one column per method, every h
                # a faint dot, the best h (the error floor) a big one.
                cost = float(np.median([r.time_per_point for r in pts])) * 1e9
                ax_t.loglog([cost] * len(pts), med, "o", ms=3, alpha=0.25, color=color)
                best = min(pts, key=lambda r: r.median)
                floors_t.append(cost), floors_e.append(max(best.median, floor))
                ax_t.loglog(
                    [cost],
                    [floors_e[-1]],
                    "o",
                    ms=8,
                    color=color,
                    mfc=color if fill else "white",
                    label=f"{method} {dtype}",
                )
                ax_t.annotate(
                    f"{method} h={best.h:.0e}",
                    (cost, floors_e[-1]),
                    fontsize=7,
                    xytext=(6, -3),
                    textcoords="offset points",
                    color=color,
                )
            analytic = [r for r in sel if r.method == "analytic"]
            for r in analytic:
                cost, err = r.time_per_point * 1e9, max(r.median, floor)
                ax_h.axhline(err, ls=style, color="k", lw=1.2, label=f"analytic {dtype}")
                ax_t.loglog(
                    [cost],
                    [err],
                    marker="*",
                    ms=15,
                    ls="none",
                    color="k",
                    mfc="gold" if fill else "white",
                    label=f"analytic {dtype}",
                )
                ax_t.annotate(
                    "analytic", (cost, err), fontsize=7, xytext=(8, -3), textcoords="offset points"
                )
            order = np.argsort(floors_t)
            ax_t.loglog(
                np.array(floors_t)[order],
                np.array(floors_e)[order],
                style,
                color="0.6",
                lw=0.8,
                zorder=0,
            )
        ax_h.set(
            xlabel="step h",
            ylabel="median angle to exact normal (rad)",
            title=f"{surface}: error against step"
            + (
                " (dashed: float32)"
                if any(r.surface == surface and r.dtype == "float32" for r in rows)
                else ""
            ),
        )
        ax_h.invert_xaxis()
        note = " (each evaluation is teapot.evaluate)" if surface == "teapot" else ""
        ax_t.set(
            xlabel="run time per point (ns, min of repeats)" + note,
            ylabel="median angle to exact normal (rad)",
            title=f"{surface}: work-precision; big dot = best h, faint = other h",
        )
        for ax in (ax_h, ax_t):
            ax.grid(True, which="major", alpha=0.3)
            ax.set_ylim(bottom=floor / 2)
            ax.xaxis.set_minor_formatter(plt.NullFormatter())
    # One legend for every panel, above them: inside an axes it covered the curves.
    from matplotlib.lines import Line2D

    present = [m for m in numerics.METHODS if any(r.method == m for r in rows)]
    handles = [Line2D([], [], color=colors[m], marker="o", ms=4, label=m) for m in present]
    handles += [
        Line2D([], [], color="k", marker="*", ms=9, mfc="gold", label="analytic"),
        Line2D([], [], color="0.4", marker="o", ms=6, label="float64: solid line, filled dot"),
        Line2D([], [], color="0.4", ls="--", marker="o", ms=6, mfc="white",
               label="float32: dashed line, open dot"),
    ]  # fmt: skip
    height = fig.get_figheight()
    fig.suptitle(
        "Normals from positions vs the analytic normals; truth: mpmath, 50 digits", y=0.995
    )
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8,
               frameon=False, bbox_to_anchor=(0.5, 1 - 0.35 / height))  # fmt: skip
    _report.save_figure(fig, path, top=1 - 0.75 / height)


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m tools.normals",
        description="Measure the analytic normals and numerical ones (forward, central, "
        "4th-order central, Richardson, complex step, over a sweep of h) against mpmath.",
        epilog="Exit status 1 when an analytic normal fails or exceeds its tolerance.",
    )
    p.add_argument(
        "scene",
        nargs="?",
        help="a scene file: check the normals of each of its objects instead, as "
        "`eggscene normals SCENE` does; --random, --seed, --json and --plot apply",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="with a scene: override a key, as eggscene render --set does",
    )
    p.add_argument("--surface", choices=("egg", "teapot", "all"), default="all")
    p.add_argument("--dtype", choices=("float64", "float32", "all"), default="all")
    p.add_argument(
        "--methods", nargs="+", choices=tuple(numerics.METHODS), default=list(numerics.METHODS)
    )
    p.add_argument(
        "--h-min",
        type=int,
        default=16,
        metavar="K",
        help="smallest step 1e-K (default 16; float32 real stencils stop at "
        f"1e-{FLOAT32_REAL_H_MIN})",
    )
    p.add_argument(
        "--random",
        type=int,
        default=200,
        metavar="N",
        help="random interior points per surface (default 200)",
    )
    p.add_argument(
        "--k-max",
        type=int,
        default=15,
        metavar="K",
        help="stiff points 1e-1 .. 1e-K from each pole / corner (default 15)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeats", type=int, default=5, help="timed runs per row (default 5)")
    p.add_argument(
        "--timing-points",
        type=int,
        default=10000,
        metavar="N",
        help="points per timed call: the sample repeated (default 10000)",
    )
    p.add_argument("--full", action="store_true", help="print every row, not only the best h")
    _report.add_output_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study, print the table (or JSON), draw the plot; 1 if an analytic normal fails."""
    p = parser()
    args = p.parse_args(argv)
    _report.check_plot_available(args, p)
    try:
        import mpmath  # noqa: F401
    except ImportError:
        p.error("the exact references need mpmath: reinstall eggscene (pip install mpmath)")
    if args.scene is not None:
        from eggscene.commands import normals as command

        args.overrides = args.set
        return command.run(args)

    samples = []
    if args.surface in ("egg", "all"):
        samples.append(egg_sample(args.random, args.seed, args.k_max))
    if args.surface in ("teapot", "all"):
        samples.append(teapot_sample(args.random, args.seed, args.k_max))
    dtypes = ("float64", "float32") if args.dtype == "all" else (args.dtype,)
    progress = _report.Progress(
        "normals", step_count(samples, dtypes, args.methods, args.h_min), quiet=args.quiet
    )
    rows = study(
        samples, dtypes, args.methods, args.h_min, args.repeats, args.timing_points, progress
    )
    progress.done()
    problems = verdicts(rows)
    best = best_rows(rows)

    if args.json is not None:
        _report.write_json(
            {
                "tool": "normals",
                "settings": {k: v for k, v in vars(args).items() if k not in ("json", "plot")},
                "sample_sizes": {s.surface: len(s) for s in samples},
                "tolerance_ulps": TOLERANCE_ULPS,
                "rows": [r.as_dict() for r in rows],
                "best": [r.as_dict() for r in best],
                "problems": problems,
                "ok": not problems,
            },
            args.json,
        )
    if args.json != "-":
        sizes = ", ".join(f"{s.surface} {len(s)} points" for s in samples)
        print(f"Angles to the exact normal (mpmath, {numerics.EXACT_DIGITS} digits); {sizes}.")
        if args.full:
            print("\nEvery step:\n" + _report.table(HEADERS, [_cells(r) for r in rows]))
        print("\nBest step per method (its error floor) and the analytic normals:")
        print(_report.table(HEADERS, [_cells(r) for r in best]))
        kinds = [r for r in rows if r.method == "analytic"]
        print("\nAnalytic normals, worst angle by kind of point (rad):")
        names = list(dict.fromkeys(k for r in kinds for k in r.by_kind))
        print(
            _report.table(
                ["surface", "dtype", *names, "tolerance"],
                [
                    [
                        r.surface,
                        r.dtype,
                        *[r.by_kind.get(k) for k in names],
                        TOLERANCE_ULPS[r.surface] * float(np.finfo(r.dtype).eps),
                    ]
                    for r in kinds
                ],
            )
        )
        print(
            "\n"
            + (
                "\n".join("FAIL " + p for p in problems)
                if problems
                else "OK: every analytic normal is within its tolerance; no NaN, zero or "
                "inward normal"
            )
        )
    if args.plot:
        plot(rows, args.plot)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
