"""The work-precision study of `python -m tools.normals`: samples of the egg and the teapot
(their stiff places included), the normals from numerical partial derivatives over a sweep of
steps and the analytic ones, each row measured against the exact normal (mpmath), and the
verdict on the analytic normals against their tolerance (`TOLERANCE_ULPS`, which
`eggscene normals` applies to a scene's egg and teapot too)."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from eggscene.geometry import egg, teapot
from eggscene.normals import check
from tools import _report, numerics

TOLERANCE_ULPS = {k: check.TOLERANCE_ULPS[k] for k in ("egg", "teapot")}
"""Ulps (of the dtype) of 1 radian the analytic normals may be off by: the library's
(`eggscene.normals.check`, which says why), applied to float32 as to float64 (measured
worst: 8 teapot ulps in float32, the control nets' rounding included)."""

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
