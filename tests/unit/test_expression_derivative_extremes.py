"""Symbolic derivatives at the extreme points where their textbook forms overflow although
the derivative itself is a float64 number (issue 24, class 4): tanh' = 1 / cosh^2 past
|x| = 710, atan' = 1 / (1 + x^2) past 1e154, atan2' = (x y' - y x') / (x^2 + y^2) for
arguments near 1e300 or 1e-300. Each is checked against mpmath at 60 digits: its numerical
differentiation where it resolves the function, a closed form where the derivative is
below what that can see (atan(1e200 u)''), and the complex step for first derivatives."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from eggscene import expression as ex
from eggscene.config.loader import load_scene_text
from eggscene.geometry import parametric

mpmath = pytest.importorskip("mpmath")


def _derived(source: str, variables: str) -> ex.Node:
    node = ex.parse(source)
    for var in variables:
        node = ex.derivative(node, var)
    return node


def _value(node: ex.Node, u: float, v: float) -> float:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow on the way is a failure too
        return float(ex.evaluate(node, np.float64(u), np.float64(v)))


def _close(got: float, exact: object) -> bool:
    """Within 1e-12 relative, or both below float64's normal range."""
    exact = float(exact)
    return abs(got - exact) <= 1e-12 * abs(exact) + 1e-300


# (formula, u, v, the derivative's variables): mpmath.diff resolves these
NUMERICAL = [
    ("tanh(800*u)", 1.0, 0.5, "uu"),  # 1 / cosh^2 = 0, then 0 * inf
    ("tanh(u*v*1000)", 0.9, 0.9, "uv"),
    ("atan2(u, 1e300)", 0.5, 0.5, "u"),  # 1e300^2 folded to inf: refused before
    ("atan2(u, 1e300)", 0.5, 0.5, "uu"),
    ("atan2(1e300*u, 1e300*v)", 0.5, 0.7, "uv"),
    ("atan2(1e-300*u, 1e-300*v)", 0.5, 0.7, "uv"),  # the squares underflow: 0 / 0
    ("atan2(1e200*sin(u), 1e200*cos(v))", 0.5, 0.7, "uv"),
    ("atan2(1e200*sin(u), 1e200*cos(v))", 0.5, 0.7, "vv"),
    ("atan(u*v)", 0.3, -0.8, "uv"),  # and the ordinary values stay exact
    ("atan2(u - 0.5, v + 0.25)", 0.1, 0.2, "uu"),
    ("tanh(u - v)", 0.25, 0.5, "uv"),
]


@pytest.mark.parametrize(("source", "u", "v", "variables"), NUMERICAL)
def test_derivatives_at_extreme_points_agree_with_mpmath(source, u, v, variables):
    mpmath.mp.dps = 60
    node = ex.parse(source)
    backend = ex.mpmath_backend()
    order = (variables.count("u"), variables.count("v"))
    exact = mpmath.diff(lambda a, b: ex.evaluate(node, a, b, backend),
                        (mpmath.mpf(u), mpmath.mpf(v)), order)  # fmt: skip
    got = _value(_derived(source, variables), u, v)
    assert np.isfinite(got) and _close(got, exact), (got, exact)


@pytest.mark.parametrize("c", [1e160, 1e200, 1e300])
def test_atan_of_a_huge_argument_has_its_exact_second_derivative(c):
    """atan(c u)'' = -2 c^3 u / (1 + c^2 u^2)^2 (about -2 / (c u^3)): the old form squared
    c u (inf) and then divided inf by inf."""
    mpmath.mp.dps = 60
    u = 0.5
    x = mpmath.mpf(c) * mpmath.mpf(u)
    exact = -2 * mpmath.mpf(c) ** 3 * mpmath.mpf(u) / (1 + x * x) ** 2
    got = _value(_derived(f"atan({c!r}*u)", "uu"), u, 0.0)
    assert _close(got, exact), (got, exact)


@pytest.mark.parametrize("source", ["atan2(u, 1e300)", "atan(1e200*u)", "tanh(800*u)",
                                    "atan2(1e-300*u, 1e-300*(v + 1))"])  # fmt: skip
def test_first_derivatives_agree_with_the_complex_step(source):
    """Im f(u + ih) / h: exact to rounding for an analytic f, no cancellation."""
    node = ex.parse(source)
    u, v, h = 0.5, 0.25, 1e-10  # h^2 below rounding; h * 1e-300 still a float64
    with np.errstate(all="ignore"):
        step = float(np.imag(ex.evaluate(node, np.complex128(u + 1j * h), np.complex128(v)))) / h
    got = _value(_derived(source, "u"), u, v)
    assert _close(got, step), (got, step)


def test_the_pole_rows_second_derivative_is_finite_where_cosh_overflows():
    """A surface whose pole row u = 1 has tanh(1000 u v) past cosh's range for v > 0.71:
    r_uv there, the pole's limit normal, was NaN (0 * inf), so the pole fell back to its
    faces; now every component is finite and agrees with mpmath."""
    s = parametric.surface("sin(pi*u)*cos(2*pi*v)", "sin(pi*u)*sin(2*pi*v)",
                           "tanh(1000*u*v)")  # fmt: skip
    v = np.linspace(0.72, 1.0, 8)
    u = np.ones_like(v)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r_uv = parametric.vector(s.r_uv, u, v)
    assert np.isfinite(r_uv).all()
    mpmath.mp.dps = 60
    z = ex.parse("tanh(1000*u*v)")
    backend = ex.mpmath_backend()
    for k in (0, len(v) - 1):
        exact = mpmath.diff(lambda a, b: ex.evaluate(z, a, b, backend),
                            (mpmath.mpf(1), mpmath.mpf(v[k])), (1, 1))  # fmt: skip
        assert _close(r_uv[k, 2], exact), (r_uv[k, 2], exact)


def test_a_formula_whose_derivative_folded_to_inf_now_loads_with_finite_normals():
    """atan2(u, 1e300) was refused at check ("its derivative: this constant part
    overflows", c * c = 1e600); with the scaled form the scene loads and its derived normals
    are those of the plane it is (y = u / 1e300: the normal is +-z to 1e-300)."""
    text = 'objects: [{shape: parametric, x: u, y: "atan2(u, 1e300)", z: v}]\nlights: []\n'
    scene = load_scene_text(text, "s.yaml")
    (shape,) = scene.shapes()
    mesh = parametric.mesh(shape, dtype=np.float64)
    assert np.isfinite(mesh.normals).all()
    assert np.allclose(np.abs(mesh.normals[:, 1]), 1.0)  # r_u x r_v = (1, 1e-300, 0) x (0, 0, 1)
