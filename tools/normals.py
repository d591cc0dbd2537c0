"""Check the analytic normals against numerical ones from positions alone: a work-precision study.

    python -m tools.normals                      # egg and teapot, float64 and float32
    python -m tools.normals --full               # every (method, h, dtype) row, not just the best
    python -m tools.normals --json out.json --plot docs/numerics/work_precision.png
    python -m tools.normals SCENE [--plot errors.png]   # every object of a scene
                                                        # (tools/normals_scene.py)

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
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from eggscene.geometry import egg, teapot
from tools import _report, numerics

TOLERANCE_ULPS = {"egg": numerics.ANALYTIC_TOLERANCE_ULPS, "teapot": 32}
"""Ulps (of the dtype) of 1 radian the analytic normals may be off by. The egg's: its tests'
4 ulps. The teapot's: 32, because its tangents come from differences of control points up to
~25 times longer than themselves near the tip of the spout (measured worst: 18 ulps in
float64; 8 in float32, the control nets' rounding included)."""

FLOAT32_REAL_H_MIN = 7
"""float32 real stencils stop at h = 1e-7: below eps32 ~ 1.2e-7, u + h == u for u ~ 1."""


@dataclass
class Sample:
    """Points on one surface: parameters (float64, before rounding to a dtype), a patch per
    point for the teapot, and what each point is ("interior", "pole", "near-pole", ...)."""

    surface: str
    u: np.ndarray
    v: np.ndarray
    kind: list[str]
    where: list[str]
    patch: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.u.size)


@dataclass
class Row:
    """One (surface, dtype, method, h): how far its normals are from the exact ones."""

    surface: str
    dtype: str
    method: str
    h: float | None
    evaluations: int
    points: int
    poles: int
    failures: dict[str, int]
    median: float
    max: float
    worst_at: str
    time_per_point: float
    by_kind: dict[str, float] = field(default_factory=dict)

    @property
    def failed(self) -> int:
        return sum(self.failures.values())

    def as_dict(self) -> dict:
        d = dict(self.__dict__)
        d["failed"] = self.failed
        return d


def egg_sample(random: int, seed: int, k_max: int = 15) -> Sample:
    """Random interior points, the poles and their 1e-k neighbours, the seam."""
    rng = np.random.default_rng(seed)
    u, v, kind, where = [], [], [], []

    def add(ui: float, vi: float, k: str, w: str) -> None:
        u.append(ui), v.append(vi), kind.append(k), where.append(w)

    for ui, vi in zip(rng.random(random), rng.random(random), strict=True):
        add(ui, vi, "interior", f"u={ui:.3g} v={vi:.3g}")
    for root in (0.0, 0.5, 1.0):
        add(root, rng.random(), "pole", f"u={root:g}")
        for k in range(1, k_max + 1):
            for sign in (1, -1):
                ui = root + sign * 10.0**-k
                if 0 <= ui <= 1:
                    add(ui, rng.random(), "near-pole", f"u={root:g}{'+-'[sign < 0]}1e-{k}")
    for vi in (0.0, 1.0):
        for ui in rng.random(max(random // 4, 4)):
            add(ui, vi, "seam", f"u={ui:.3g} v={vi:g}")
    return Sample("egg", np.array(u), np.array(v), kind, where)


def teapot_sample(random: int, seed: int, k_max: int = 15) -> Sample:
    """Random points on random patches, the degenerate corners and their 1e-k neighbours."""
    rng = np.random.default_rng(seed + 1)
    p, u, v, kind, where = [], [], [], [], []
    for patch in rng.integers(0, teapot.PATCH_COUNT, random):
        ui, vi = rng.random(2)
        p.append(patch), u.append(ui), v.append(vi), kind.append("interior")
        where.append(f"patch {patch} u={ui:.3g} v={vi:.3g}")
    for patch, cu, cv in teapot.DEGENERATE_CORNERS:
        p.append(patch), u.append(cu), v.append(cv), kind.append("corner")
        where.append(f"patch {patch} u={cu:g} v={cv:g}")
        for k in range(1, k_max + 1):
            ui = cu + 10.0**-k if cu < 0.5 else cu - 10.0**-k
            p.append(patch), u.append(ui), v.append(cv), kind.append("near-corner")
            where.append(f"patch {patch} u={cu:g}+1e-{k} v={cv:g}")
    return Sample("teapot", np.array(u), np.array(v), kind, where, np.array(p))


def _surface_functions(
    surface: str, patches: np.ndarray | None
) -> tuple[numerics.Position, Callable, Callable]:
    """(position, analytic normal, exact reference) of `surface`; the teapot's at `patches`,
    one patch index per point."""
    if surface == "egg":
        return egg.position, egg.normal, numerics.exact_egg

    def evaluate(u: np.ndarray, v: np.ndarray, dtype: np.dtype) -> tuple[np.ndarray, ...]:
        # float32: the control nets rounded and every step in float32
        return teapot.evaluate(patches, u, v, dtype=dtype)

    def position(u: np.ndarray, v: np.ndarray, dtype: np.dtype) -> np.ndarray:
        return evaluate(u, v, dtype)[0]

    def normal(u: np.ndarray, v: np.ndarray, dtype: np.dtype) -> np.ndarray:
        return evaluate(u, v, dtype)[1]

    def reference(u: np.ndarray, v: np.ndarray) -> numerics.Reference:
        return numerics.exact_teapot(teapot.CONTROL_NETS[patches], u, v)

    return position, normal, reference


def _time_per_point(
    compute: Callable[..., np.ndarray], u: np.ndarray, v: np.ndarray, repeats: int
) -> float:
    """Seconds per point of ``compute(u, v)``: the minimum over `repeats` timed calls, after
    one warm-up call, divided by the number of points."""
    compute(u, v)
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        compute(u, v)
        best = min(best, time.perf_counter() - start)
    return best / u.size


def _measure(
    sample: Sample, normals: np.ndarray, reference: numerics.Reference, include_poles: bool
) -> dict:
    """Angles, failures and the worst point of `normals` against `reference`."""
    kinds = numerics.classify(normals, reference)
    failed = np.zeros(len(sample), dtype=bool)
    for mask in kinds.values():
        failed |= mask
    counted = np.ones(len(sample), dtype=bool) if include_poles else ~reference.pole
    ok = counted & ~failed
    angles = numerics.angle_to_reference(np.where(ok[:, None], normals, 0), reference.pair)
    good = angles[ok]
    worst = int(np.flatnonzero(ok)[np.argmax(good)]) if good.size else -1
    by_kind = {}
    for kind in dict.fromkeys(sample.kind):
        sel = ok & (np.array(sample.kind) == kind)
        if sel.any():
            by_kind[kind] = float(angles[sel].max())
    return {
        "points": int(counted.sum()),
        "poles": 0 if include_poles else int(reference.pole.sum()),
        "failures": {k: int((m & counted).sum()) for k, m in kinds.items()},
        "median": float(np.median(good)) if good.size else float("nan"),
        "max": float(good.max()) if good.size else float("nan"),
        "worst_at": sample.where[worst] if worst >= 0 else "-",
        "by_kind": by_kind,
    }


def steps(h_min: int, h_max: int = 1) -> list[float]:
    """h = 1e-h_max ... 1e-h_min, one per decade."""
    return [10.0**-k for k in range(h_max, h_min + 1)]


def study(
    samples: Sequence[Sample],
    dtypes: Sequence[str] = ("float64", "float32"),
    methods: Sequence[str] = tuple(numerics.METHODS),
    h_min: int = 16,
    repeats: int = 5,
    timing_points: int = 10000,
    progress: _report.Progress | None = None,
) -> list[Row]:
    """Every (surface, dtype, method, h) row and one analytic row per (surface, dtype).

    Errors are measured on the sample; run times on the sample repeated to `timing_points`
    points, so that they are the vectorised cost per point, not numpy's per-call overhead.
    The teapot is evaluated by `teapot.evaluate` in float64 and in float32 (control nets
    rounded to float32), without the complex step (its evaluation
    is real); float32 real stencils stop at `FLOAT32_REAL_H_MIN`.
    """
    rows = []
    for sample in samples:
        size = max(timing_points, len(sample))
        position, analytic, exact = _surface_functions(sample.surface, sample.patch)
        timed = _surface_functions(
            sample.surface, None if sample.patch is None else np.resize(sample.patch, size)
        )
        for name in dtypes:
            dtype = np.dtype(name)
            u, v = sample.u.astype(dtype), sample.v.astype(dtype)
            u_t, v_t = np.resize(u, size), np.resize(v, size)
            reference = exact(u.astype(np.float64), v.astype(np.float64))

            if progress:
                progress.step(f"{sample.surface} {name} analytic")
            measured = _measure(sample, analytic(u, v, dtype), reference, include_poles=True)
            seconds = _time_per_point(
                lambda a, b, dt=dtype, t=timed: t[1](a, b, dt), u_t, v_t, repeats
            )
            rows.append(
                Row(sample.surface, name, "analytic", None, 1, time_per_point=seconds, **measured)
            )
            for method in methods:
                spec = numerics.METHODS[method]
                if spec.complex_step and sample.surface == "teapot":
                    continue
                low = (
                    h_min
                    if spec.complex_step or dtype == np.float64
                    else min(h_min, FLOAT32_REAL_H_MIN)
                )
                for h in steps(low):
                    if progress:
                        progress.step(f"{sample.surface} {name} {method} h={h:.0e}")

                    def numerical(
                        u: np.ndarray,
                        v: np.ndarray,
                        method: str = method,
                        h: float = h,
                        dtype: np.dtype = dtype,
                        position: numerics.Position = position,
                    ) -> np.ndarray:
                        return numerics.numerical_normal(position, u, v, method, h, dtype)

                    normals = numerical(u, v)
                    side = np.sign(np.sum(normals.astype(np.float64) * reference.hi, axis=-1))
                    normals = normals * np.where(side < 0, -1, 1).astype(dtype)[:, None]
                    measured = _measure(sample, normals, reference, include_poles=False)
                    seconds = _time_per_point(
                        lambda a, b, f=numerical, p=timed[0]: f(a, b, position=p), u_t, v_t, repeats
                    )
                    rows.append(
                        Row(
                            sample.surface,
                            name,
                            method,
                            h,
                            spec.evaluations,
                            time_per_point=seconds,
                            **measured,
                        )
                    )
    return rows


def step_count(
    samples: Sequence[Sample], dtypes: Sequence[str], methods: Sequence[str], h_min: int
) -> int:
    """How many rows `study` will make (for the progress line)."""
    total = 0
    for sample in samples:
        for name in dtypes:
            total += 1
            for method in methods:
                spec = numerics.METHODS[method]
                if spec.complex_step and sample.surface == "teapot":
                    continue
                real32 = name == "float32" and not spec.complex_step
                total += len(steps(min(h_min, FLOAT32_REAL_H_MIN) if real32 else h_min))
    return total


def best_rows(rows: Sequence[Row]) -> list[Row]:
    """Per (surface, dtype, method): the row of the step with the smallest median error
    (the method's optimal step and its error floor), and the analytic rows."""
    best: dict[tuple[str, str, str], Row] = {}
    for row in rows:
        key = (row.surface, row.dtype, row.method)
        if row.failed or np.isnan(row.median):
            continue
        if key not in best or row.median < best[key].median:
            best[key] = row
    return list(best.values())


def verdicts(rows: Sequence[Row]) -> list[str]:
    """What is wrong with the analytic normals, one line each; empty when nothing is."""
    problems = []
    for row in rows:
        if row.method != "analytic":
            continue
        limit = TOLERANCE_ULPS[row.surface] * float(np.finfo(np.dtype(row.dtype)).eps)
        if row.failed:
            problems.append(
                f"{row.surface} {row.dtype}: {row.failed} analytic normals fail {row.failures}"
            )
        if not row.max <= limit:
            problems.append(
                f"{row.surface} {row.dtype}: analytic normal {row.max:.3g} rad "
                f"from the exact one at {row.worst_at} (tolerance {limit:.3g})"
            )
    return problems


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
        help="a scene file: check the normals of each of its objects instead (egg, teapot, "
        "parametric derived or given, meshes); --random, --seed, --json and --plot apply",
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
        p.error("the exact references need mpmath: pip install mpmath (or eggscene[tools])")
    if args.scene is not None:
        from tools import normals_scene

        return normals_scene.main(args)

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
