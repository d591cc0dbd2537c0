"""tools.normals and eggscene.numerics: small runs of the study, asserted on their numbers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from eggscene import numerics
from eggscene.geometry import egg
from tools import _report
from tools import normals as tool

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


def test_an_inward_analytic_normal_fails_the_run(monkeypatch, capsys):
    original = egg.normal

    def flipped(u, v, dtype=np.float64):
        n = original(u, v, dtype)
        return np.where((np.asarray(u) > 0.5)[..., None], -n, n)

    monkeypatch.setattr(tool.egg, "normal", flipped)
    code = tool.main(
        ["--surface", "egg", "--dtype", "float64", "--methods", "central", "--random", "8",
         "--k-max", "2", "--repeats", "1", "--timing-points", "100", "--quiet"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL egg float64" in out and "inward" in out


def test_teapot_analytic_normals_at_the_degenerate_corners():
    sample = tool.teapot_sample(random=12, seed=0, k_max=4)
    rows = tool.study([sample], ("float64",), ("central4",), h_min=3, repeats=1,
                      timing_points=200)  # fmt: skip
    analytic = next(r for r in rows if r.method == "analytic")
    assert analytic.failed == 0
    assert analytic.by_kind["corner"] <= 1e-15
    assert analytic.by_kind["near-corner"] <= 1e-15
    assert tool.verdicts(rows) == []
    # the bottom's four patches have their whole u = 0 row collapsed: 8 corners, no direction
    central4 = [r for r in rows if r.method == "central4"]
    assert all(r.poles == 8 for r in central4)
    best = min(central4, key=lambda r: r.median)
    assert best.median < 1e-13 and analytic.max < best.max


def test_main_writes_json_and_exits_zero(tmp_path, capsys):
    out = tmp_path / "normals.json"
    code = tool.main(
        ["--surface", "egg", "--methods", "forward", "complex", "--random", "6", "--k-max", "3",
         "--h-min", "10", "--repeats", "1", "--timing-points", "100", "--quiet",
         "--json", str(out)]
    )  # fmt: skip
    assert code == 0
    data = json.loads(out.read_text())
    assert data["ok"] is True and data["problems"] == []
    methods = {(r["method"], r["dtype"]) for r in data["rows"]}
    assert ("complex", "float32") in methods and ("analytic", "float64") in methods
    row = next(r for r in data["rows"] if r["method"] == "forward" and r["h"] == 1e-5)
    assert row["evaluations"] == 3 and row["time_per_point"] > 0
    assert "Best step per method" in capsys.readouterr().out


def test_help_and_plot_without_matplotlib(monkeypatch, capsys):
    with pytest.raises(SystemExit) as exit_help:
        tool.main(["--help"])
    assert exit_help.value.code == 0
    assert "complex step" in capsys.readouterr().out
    monkeypatch.setattr(_report, "have_matplotlib", lambda: False)
    with pytest.raises(SystemExit) as exit_plot:
        tool.main(["--plot", "x.png"])
    assert exit_plot.value.code == 2
    assert "matplotlib" in capsys.readouterr().err


# ------------------------------------------------------------------- eggscene.numerics


def test_angle_between_resolves_tiny_angles():
    a = np.array([[1.0, 0.0, 0.0]])
    b = np.array([[1.0, 1e-12, 0.0]])
    assert numerics.angle_between(a, b)[0] == pytest.approx(1e-12, rel=1e-12)
    assert numerics.angle_between(a, -a)[0] == pytest.approx(np.pi)
    # acos(a . b) would give 0 here: 1 - 1e-24 / 2 rounds to 1
    assert numerics.angle_between(a * 5, b * 3)[0] > 0


def test_angle_to_reference_resolves_below_float64_spacing():
    hi = np.array([[0.6, 0.8, 0.0]])
    lo = np.zeros_like(hi)
    nudged = hi + np.array([[0.0, 0.0, 1e-17]])  # z of 1e-17 is representable
    angle = numerics.angle_to_reference(nudged, (hi, lo))[0]
    assert angle == pytest.approx(1e-17, rel=1e-2)


def test_complex_step_partials_match_the_exact_derivative():
    u, v = np.array([0.3, 0.5 - 1e-9]), np.array([0.7, 0.1])
    r_u, r_v = numerics.partials(egg.position, u, v, "complex", 1e-30)
    f1 = -450 * u**4 + 900 * u**3 - 810 * u**2 + 360 * u - 45
    g1 = 640 * u**3 - 960 * u**2 + 320 * u
    expected = np.stack([f1 * np.cos(np.pi * v), g1, f1 * np.sin(np.pi * v)], axis=-1)
    np.testing.assert_allclose(r_u[0], expected[0], rtol=1e-14)
    assert np.abs(r_v[:, 1]).max() == 0


@pytest.mark.parametrize(("method", "order"), [("forward", 1), ("central", 2), ("central4", 4)])
def test_truncation_error_falls_with_the_stated_order(method, order):
    u, v = np.array([0.3]), np.array([0.2])
    exact, _ = numerics.partials(egg.position, u, v, "complex", 1e-30)
    errors = [
        np.abs(numerics.partials(egg.position, u, v, method, h)[0] - exact).max()
        for h in (1e-2, 5e-3)
    ]
    assert errors[0] / errors[1] == pytest.approx(2**order, rel=0.15)
    assert numerics.METHODS[method].order == order
