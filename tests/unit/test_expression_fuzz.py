"""Random formulas within the language's limits: `check` stays bounded in work (lines run and
memory, counted: no time is asserted, as a loaded machine would fail it), and a formula that
loads builds a mesh without NaN: its proof of finiteness is sound. `max_examples` is modest to
keep CI short; no per-example `deadline`, a timing assert by another name."""

from __future__ import annotations

import numpy as np
import pytest
from counted_work import lines_and_peak
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eggscene import SceneError, load_scene_text
from eggscene.config import expression as ex
from eggscene.geometry import bounds, parametric

# hypothesis warns that this recursive strategy's repr is large; it is never shown
pytestmark = pytest.mark.filterwarnings("ignore::hypothesis.errors.HypothesisWarning")

leaves = st.one_of(
    st.sampled_from(["u", "v", "pi", "e", "0", "1", "2", "0.5"]),
    st.floats(-1e308, 1e308, allow_nan=False).map(repr),
    st.sampled_from(["1e300", "1e-300", "1e30", "3e38", "1e200"]),
)


def _combine(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    unary = st.tuples(st.sampled_from(ex.UNARY), inner).map(lambda t: f"{t[0]}({t[1]})")
    binary = st.tuples(st.sampled_from(["+", "-", "*", "/", "**"]), inner, inner).map(
        lambda t: f"({t[1]}){t[0]}({t[2]})")
    calls = st.tuples(st.sampled_from(ex.BINARY), inner, inner).map(
        lambda t: f"{t[0]}({t[1]}, {t[2]})")
    return st.one_of(unary, binary, calls, inner.map(lambda s: f"-({s})"))


formulas = st.recursive(leaves, _combine, max_leaves=24).filter(
    lambda s: len(s) <= ex.MAX_LENGTH)


def _scene(x: str, y: str, resolution: int) -> str:
    return (f'objects:\n  - shape: parametric\n    x: "{x}"\n    y: "{y}"\n    z: "u + v"\n'
            f"    resolution: {resolution}\nlights: []\n")  # fmt: skip


def _parsed(source: str) -> ex.Node | None:
    try:
        return ex.parse(source)
    except ex.ExpressionError:  # a constant part that overflows (asin(pi)): refused, fine
        return None


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas, formulas)
def test_check_is_bounded_and_a_loaded_surface_has_no_nan(x, y):
    loaded = []

    def check() -> None:
        parametric.surface.cache_clear()  # each example counted from cold caches
        bounds.coarse_box.cache_clear()
        try:
            loaded.append(load_scene_text(_scene(x, y, 24), "fuzz.yaml"))
        except SceneError:
            pass

    lines, peak = lines_and_peak(check, memory=True)
    # over 400 examples at most 22,311 lines and 115 kB were measured
    assert lines < 200_000 and peak < 10_000_000, (lines, peak, x, y)
    if not loaded:
        return
    shape = loaded[0].objects[0].shape
    try:
        mesh = parametric.mesh(shape)
    except ex.ExpressionError:  # pragma: no cover - parsed at load
        raise
    except ValueError as error:  # BuildError: a surface that collapses, said as such
        assert "no area" in str(error)
        return
    assert np.isfinite(mesh.positions).all(), (x, y)
    assert np.isfinite(mesh.normals).all(), (x, y)
    assert np.abs(mesh.positions).max() <= 1e30


@settings(max_examples=100, deadline=None)
@given(formulas)
def test_a_proven_bound_holds_on_the_grid(source):
    node = _parsed(source)
    if node is None:
        return
    if not ex.bounded(node, (0.0, 1.0), (0.0, 1.0), limit=1e30):
        return
    u, v = np.linspace(0, 1, 17)[:, None], np.linspace(0, 1, 17)[None, :]
    with np.errstate(all="ignore"):
        value = np.broadcast_to(ex.evaluate(node, u, v), (17, 17))
    assert np.isfinite(value).all() and np.abs(value).max() <= 1e30, source


@settings(max_examples=60, deadline=None)
@given(formulas)
def test_derivatives_stay_linear_in_the_formula(source):
    node = _parsed(source)
    if node is None:
        return
    size = ex.program([node]).size
    try:
        d = ex.derivative(node, "u")
        dv = ex.derivative(d, "v")
    except ex.ExpressionError:
        return  # a constant of the derivative overflows: check refuses it, located there
    assert ex.program([d, dv]).size <= 40 * size + 10
