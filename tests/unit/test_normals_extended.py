"""eggscene.normals.extended: the long-double references agree with mpmath's to ~1e-18 where
they are sure, and leave the poles (doubtful) to mpmath."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from eggscene.geometry import parametric, teapot
from eggscene.normals import angles, exact, extended

pytest.importorskip("mpmath")
pytestmark = pytest.mark.skipif(not extended.available(), reason="numpy has no long double here")

ROOT = Path(__file__).resolve().parents[2]
CLOSE = 1e-17  # long double's rounding is ~1e-19; float64's tolerances start at 8.9e-16


def _angle(normal: np.ndarray, reference: angles.Reference) -> np.ndarray:
    wide = reference.hi.astype(normal.dtype) + reference.lo.astype(normal.dtype)
    return angles.angle_between(normal, wide).astype(np.float64)


def test_the_egg_agrees_with_mpmath_and_its_poles_are_doubtful():
    rng = np.random.default_rng(5)
    u = np.r_[rng.random(60), 0.0, 0.5, 1.0, 1 - 1e-3]
    v = np.r_[rng.random(60), 0.3, 0.3, 0.3, 0.7]
    normal, doubtful = extended.egg(u, v)
    assert list(np.flatnonzero(doubtful)) == [60, 61, 62]
    assert _angle(normal, exact.exact_egg(u, v))[~doubtful].max() < CLOSE


def test_the_teapot_agrees_with_mpmath():
    rng = np.random.default_rng(6)
    p = rng.integers(0, teapot.PATCH_COUNT, 60)
    u, v = rng.random(60), rng.random(60)
    normal, doubtful = extended.teapot(teapot.CONTROL_NETS[p], u, v)
    reference = exact.exact_teapot(teapot.CONTROL_NETS[p], u, v)
    assert not doubtful.any() and _angle(normal, reference).max() < CLOSE
    # the bottom's centre: its whole u = 0 row is one point, r_v = 0 there
    _, doubtful = extended.teapot(teapot.CONTROL_NETS[[20]], [0.0], [0.4])
    assert doubtful.all()


@pytest.mark.parametrize("name", ["egg_parametric.yaml", "torus.yaml"])
def test_a_parametric_shape_agrees_with_mpmath(name):
    (item,) = load_scene(str(ROOT / "scenes" / name)).draw_items()
    shape = item.node.shape
    flip = parametric.grid(shape).flip
    rng = np.random.default_rng(7)
    (u0, u1), (v0, v1) = shape.u_range, shape.v_range
    u, v = u0 + (u1 - u0) * rng.random(40), v0 + (v1 - v0) * rng.random(40)
    normal, doubtful = extended.parametric(shape, u, v, flip)
    assert not doubtful.any()
    assert _angle(normal, exact.exact_parametric(shape, u, v, flip)).max() < CLOSE


def test_reference_hands_the_doubtful_points_to_mpmath():
    u, v = np.array([0.2, 0.0, 0.7]), np.array([0.1, 0.5, 0.9])
    asked = []

    def sure(index: np.ndarray) -> angles.Reference:
        asked.append(list(index))
        return exact.exact_egg(u[index], v[index])

    reference, confirmed = extended.reference(*extended.egg(u, v), sure)
    assert asked == [[1]] and list(confirmed) == [False, True, False]
    assert reference.pole.tolist() == [False, True, False]
    np.testing.assert_allclose(reference.hi[1], exact.exact_egg([0.0], [0.5]).hi[0])
