"""eggscene.export.shapes: formulas written as code, and how each kind of shape is drawn."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eggscene import expression as ex
from eggscene import geometry
from eggscene.export import c, pyopengl, shapes
from eggscene.geometry import egg, parametric
from eggscene.scene import Egg, Parametric, Teapot

FORMULAS = [
    "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u) * cos(pi*v)",
    "2 / 3 * u - v / (1 + u*u) / 2",
    "-(u - v) - -u + (u + v)",
    "abs(u - 0.3) * min(u, v) + max(sin(u), cos(v)) ** 2",
    "atan2(v - 0.5, u + 0.1) + sqrt(1 + u) * exp(-v) + log(2 + v) * tanh(u)",
    "pow(1 + u, 2.5) - sinh(v) * cosh(u) + asin(u / 2) - acos(v / 2) + atan(u) + tan(v)",
]
NAMES = {name: getattr(math, name) for name in (
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "log",
    "sqrt", "fabs", "pow", "pi")}  # fmt: skip
NAMES.update(min=min, max=max)


@pytest.mark.parametrize("source", FORMULAS)
def test_python_code_evaluates_as_eggscene_does(source):
    node = ex.parse(source)
    terms = [node, ex.derivative(node, "u"), ex.derivative(node, "v")]  # select, sign too
    rng = np.random.default_rng(1)
    for tree in terms:
        text = shapes.Formula(tree).code(pyopengl.SYNTAX)
        for u, v in rng.uniform(0.05, 0.95, (20, 2)):
            scope = {**NAMES, "u": float(u), "v": float(v)}  # floats, as the program has
            ours = eval(text, {"__builtins__": {}}, scope)  # noqa: S307
            assert ours == pytest.approx(float(ex.evaluate(tree, u, v)), rel=1e-12, abs=1e-12)


def test_c_code_never_divides_integers_and_names_pi():
    text = shapes.formula("2 / 3 * u + pi * v").code(c.SYNTAX)
    assert text == "2.0 * u / 3.0 + PI * v"  # eggscene's order: the factors, then each divisor
    assert shapes.formula("abs(u) + min(u, v)").code(c.SYNTAX) == "fabs(u) + fmin(u, v)"


def test_a_minus_before_a_minus_is_parenthesised():
    # C reads `--u` as a decrement
    assert "--" not in shapes.formula("-(-u * v)").code(c.SYNTAX)
    assert "--" not in shapes.formula("u - -v").code(c.SYNTAX)


def test_the_egg_loops_compute_eggscenes_egg():
    code = shapes.shape_code(Egg(16))
    assert isinstance(code, shapes.GridShape) and code.normal == "formula"
    u = v = np.arange(17) / 16
    points = np.stack([f.values(u[:, None], v[None, :]) for f in code.position], -1)
    np.testing.assert_allclose(points, egg.position(u[:, None], v[None, :]), atol=1e-12)
    normals = shapes.loop_normals(code, u, v)
    np.testing.assert_allclose(normals, egg.normal(u[:, None], v[None, :]), atol=1e-12)
    # the upper half (r_u x r_v inward) is wound the other way round
    assert code.reversed_cells == ((8, 16, 0, 16),)


def with_fix(code: shapes.GridShape, normals: np.ndarray) -> np.ndarray:
    """The loops' normals after the program writes the fixed ones over them."""
    out = normals.copy()
    for i, n in code.fix.rows:
        out[i, :] = n
    for j, n in code.fix.columns:
        out[:, j] = n
    for i, j, n in code.fix.points:
        out[i, j] = n
    return out


def test_poles_get_eggscenes_limit_normal_as_constants():
    sphere = Parametric(x="cos(2*pi*u)*sin(pi*v)", y="cos(pi*v)",
                   z="sin(2*pi*u)*sin(pi*v)", grid=(16, 8), normals="derived")  # fmt: skip
    code = shapes.shape_code(sphere)
    # v = 0 collapses to the top pole, where r_u x r_v is exactly 0 (sin(0) = 0); at v = 1
    # sin(pi) is 1.2e-16, enough for the loops' own normal to be the limit already
    assert code.normal == "derived" and code.fix.columns[0][0] == 0
    np.testing.assert_allclose(code.fix.columns[0][1], (0, 1, 0), atol=1e-12)
    g = parametric.grid(sphere)
    wanted = geometry.build(sphere, np.float64).normals[g.vertex]
    assert np.abs(shapes.loop_normals(code, g.u, g.v) - wanted).max() > 0.5  # without the fix
    np.testing.assert_allclose(with_fix(code, shapes.loop_normals(code, g.u, g.v)), wanted,
                               atol=shapes.NORMAL_TOLERANCE)  # fmt: skip


def test_the_parametric_egg_has_its_three_poles_fixed():
    egg_shape = Parametric(x=shapes.EGG_POSITION[0], y=shapes.EGG_POSITION[1],
                      z=shapes.EGG_POSITION[2], grid=(32, 32), normals="derived")  # fmt: skip
    code = shapes.shape_code(egg_shape)
    assert sorted(i for i, _ in code.fix.rows) == [0, 16, 32]
    g = parametric.grid(egg_shape)
    wanted = geometry.build(egg_shape, np.float64).normals[g.vertex]
    np.testing.assert_allclose(with_fix(code, shapes.loop_normals(code, g.u, g.v)), wanted,
                               atol=shapes.NORMAL_TOLERANCE)  # fmt: skip


def test_an_inward_parametrisation_is_wound_the_other_way():
    torus = Parametric(x="(3 + cos(2*pi*v)) * cos(2*pi*u)", y="sin(2*pi*v)",
                  z="(3 + cos(2*pi*v)) * sin(2*pi*u)", grid=(16, 8), normals="derived")
    code = shapes.shape_code(torus)
    assert code.reversed_cells == ((0, 16, 0, 8),) and not code.fix


@pytest.mark.parametrize(
    "shape, kind",
    [
        (Teapot(8, size=2.0), shapes.GlutTeapot),
        (Teapot(5, size=2.0), shapes.ArrayShape),
        (Teapot(8, normals="faceted"), shapes.ArrayShape),
    ],
)
def test_glut_draws_the_teapot_only_at_its_own_resolution(shape, kind):
    code = shapes.shape_code(shape)
    assert isinstance(code, kind)
    if kind is shapes.ArrayShape:
        assert "glutSolidTeapot always draws freeglut's resolution 8" in code.comment
