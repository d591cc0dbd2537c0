"""tools.normals_study: small runs of the study, asserted on their numbers."""

from __future__ import annotations

import numpy as np
import pytest

from eggscene.geometry import egg
from tools import normals_study as tool
from tools import numerics

pytest.importorskip("mpmath")


@pytest.fixture(scope="module")
def egg_rows() -> list[tool.Row]:
    sample = tool.egg_sample(random=24, seed=3, k_max=15)
    return tool.study([sample], ("float64", "float32"), repeats=1, timing_points=2000)


def _best(rows: list[tool.Row], dtype: str) -> dict[str, tool.Row]:
    return {r.method: r for r in tool.best_rows(rows) if r.dtype == dtype}


@pytest.mark.parametrize(
    ("method", "low", "high"),
    [
        ("forward", 1e-9, 1e-7),  # sqrt(eps)
        ("central", 1e-12, 1e-10),  # eps^(2/3)
        ("central4", 1e-14, 1e-12),  # eps^(4/5)
        ("complex", 1e-17, 1e-15),  # eps: no cancellation
    ],
)
def test_float64_error_floors_are_in_their_decades(egg_rows, method, low, high):
    best = _best(egg_rows, "float64")[method]
    assert low <= best.median <= high, (method, best.h, best.median)


def test_the_optimal_steps_are_where_theory_puts_them(egg_rows):
    best = _best(egg_rows, "float64")
    assert 1e-10 <= best["forward"].h <= 1e-7
    assert 1e-7 <= best["central"].h <= 1e-4
    assert best["complex"].h <= 1e-8  # any small h: the complex step has no cancellation


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_analytic_normals_beat_every_numerical_method(egg_rows, dtype):
    best = _best(egg_rows, dtype)
    analytic = best.pop("analytic")
    complex_step = best.pop("complex")
    for method, row in best.items():
        assert analytic.max < row.max / 10, (dtype, method, analytic.max, row.max)
        assert analytic.median < row.median / 10, (dtype, method)
    # The complex step reaches the rounding level too; the analytic normals are no worse.
    assert analytic.median <= complex_step.median
    assert analytic.max <= 1.5 * complex_step.max


def test_analytic_normals_are_within_tolerance_everywhere(egg_rows):
    analytic = [r for r in egg_rows if r.method == "analytic"]
    assert len(analytic) == 2
    for row in analytic:
        assert row.failed == 0
        assert row.points == 24 + 63 + 12  # poles included: the analytic normal is defined there
        assert row.max <= numerics.tolerance(row.dtype)
        assert {"pole", "near-pole", "seam", "interior"} <= set(row.by_kind)
    assert tool.verdicts(egg_rows) == []


def test_poles_are_counted_apart_from_numerical_failures(egg_rows):
    rows = [r for r in egg_rows if r.method == "central" and r.dtype == "float64"]
    # u = 0, 1/2, 1 exactly: r_v vanishes, so numerical normals have no direction there
    assert all(r.poles == 3 and r.points == 24 + 60 + 12 for r in rows)
    best = _best(egg_rows, "float64")["central"]
    assert best.failed == 0
    # In float32 the points within ~1e-8 of 1/2 and 1 round onto the poles.
    rows32 = [r for r in egg_rows if r.method == "central" and r.dtype == "float32"]
    assert all(r.poles > 3 for r in rows32)


def test_float32_steps_below_eps_are_failures_not_errors():
    """With h far below eps32 the step vanishes: zero partials, a NaN normal, counted."""
    sample = tool.egg_sample(random=8, seed=1, k_max=2)
    u, v = sample.u.astype(np.float32), sample.v.astype(np.float32)
    n = numerics.numerical_normal(egg.position, u, v, "forward", 1e-12, np.float32)
    reference = numerics.exact_egg(u.astype(float), v.astype(float))
    kinds = numerics.classify(n, reference)
    assert kinds["nan"].sum() + kinds["zero"].sum() > 0


REAL_METHODS = [m for m, spec in numerics.METHODS.items() if not spec.complex_step]


@pytest.fixture(scope="module")
def teapot_rows() -> list[tool.Row]:
    sample = tool.teapot_sample(random=12, seed=0, k_max=4)
    return tool.study([sample], ("float64", "float32"), REAL_METHODS, repeats=1,
                      timing_points=200)  # fmt: skip


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_teapot_analytic_normals_at_the_degenerate_corners(teapot_rows, dtype):
    rows = [r for r in teapot_rows if r.dtype == dtype]
    analytic = next(r for r in rows if r.method == "analytic")
    assert analytic.failed == 0 and analytic.points == 12 + 16 * 5
    assert analytic.max <= tool.TOLERANCE_ULPS["teapot"] * np.finfo(dtype).eps
    assert analytic.by_kind["corner"] <= 1e-15  # exactly (0, +-1, 0) in either dtype
    assert analytic.by_kind["near-corner"] <= 2 * np.finfo(dtype).eps
    assert tool.verdicts(teapot_rows) == []
    # the bottom's four patches have their whole u = 0 row collapsed: 8 corners, no direction
    assert all(r.poles == 8 for r in rows if r.method != "analytic")


@pytest.mark.parametrize("dtype", ["float64", "float32"])
@pytest.mark.parametrize("method", REAL_METHODS)
def test_teapot_analytic_normals_beat_every_real_method(teapot_rows, dtype, method):
    """Against each real stencil over its whole sweep of h: its best step's median, and
    the smallest worst case any step reaches (bicubics favour central4 at large h: its
    truncation error vanishes for cubics, so only the rounding is left)."""
    analytic = next(r for r in teapot_rows if r.method == "analytic" and r.dtype == dtype)
    steps = [r for r in teapot_rows if r.method == method and r.dtype == dtype]
    assert len(steps) == (16 if dtype == "float64" else tool.FLOAT32_REAL_H_MIN)
    best = _best(teapot_rows, dtype)[method]
    assert analytic.median < best.median / 10, (method, best.h, best.median)
    worst_cases = [r.max for r in steps if not r.failed and not np.isnan(r.max)]
    assert analytic.max < min(worst_cases) / 2, (method, analytic.max, min(worst_cases))
