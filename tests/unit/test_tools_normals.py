"""tools.normals and tools.numerics: small runs of the study, asserted on their numbers."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from eggscene.geometry import egg
from tools import _report, numerics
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


def test_a_slightly_tilted_analytic_normal_fails_the_tolerance(monkeypatch, capsys):
    """Outward still, but 1e-12 rad off: far past the 4-ulp tolerance (8.9e-16 rad)."""
    original = egg.normal

    def tilted(u, v, dtype=np.float64):
        n = original(u, v, dtype)
        axis = np.eye(3)[np.argmin(np.abs(n), axis=-1)]  # the least parallel to n
        side = np.cross(n, axis)
        side /= np.linalg.norm(side, axis=-1, keepdims=True)
        return (n + 1e-12 * side).astype(dtype)  # |n| = 1 + 5e-25: 1 in float64

    monkeypatch.setattr(tool.egg, "normal", tilted)
    code = tool.main(
        ["--surface", "egg", "--dtype", "float64", "--methods", "central", "--random", "8",
         "--k-max", "2", "--repeats", "1", "--timing-points", "100", "--quiet"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 1
    (fail,) = [line for line in out.splitlines() if line.startswith("FAIL")]
    assert fail.startswith("FAIL egg float64: analytic normal 1e-12 rad from the exact one")
    assert "(tolerance 8.88e-16)" in fail
    assert "inward" not in out and "fail {" not in out  # no analytic normal counted failed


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


SMALL_RUN = ["--methods", "central", "complex", "--random", "4", "--k-max", "2", "--h-min", "6",
             "--repeats", "1", "--timing-points", "50"]  # fmt: skip


def test_main_draws_the_plot(tmp_path):
    path = tmp_path / "x.png"
    assert tool.main([*SMALL_RUN, "--quiet", "--plot", str(path)]) == 0
    with Image.open(path) as image:
        image.verify()
    with Image.open(path) as image:
        assert image.format == "PNG"
        # both surfaces: two rows of (error against h, work-precision) panels
        assert 1000 <= image.width <= 2000 and 800 <= image.height <= 1600


def test_main_shows_progress_on_stderr(capsys):
    assert tool.main(["--surface", "egg", "--dtype", "float64", *SMALL_RUN]) == 0
    err = capsys.readouterr().err
    total = 1 + 6 + 6  # analytic, central and complex at h = 1e-1 .. 1e-6
    assert f"normals: 1/{total} egg float64 analytic" in err
    assert f"normals: {total}/{total}" in err and f"normals: done, {total} steps" in err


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


# ------------------------------------------------------------------- tools.numerics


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
