"""Parametric shapes: the welded, oriented mesh and its exact derived normals."""

from __future__ import annotations

import numpy as np
import pytest

from eggscene.geometry import build, egg, parametric
from eggscene.scene import Parametric

F = "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)"
EGG = Parametric(x=F + "*cos(pi*v)", y="160*u**4 - 320*u**3 + 160*u**2",
            z=F + "*sin(pi*v)", grid=(64, 64))
TORUS = Parametric(x="(3 + cos(2*pi*v)) * cos(2*pi*u)", y="sin(2*pi*v)",
              z="(3 + cos(2*pi*v)) * sin(2*pi*u)", grid=(48, 24))


def angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("ij,ij->i", a, b))


def test_the_parametric_egg_is_the_builtin_egg():
    mine, ref = build(EGG, np.float64), egg.mesh(64, dtype=np.float64)
    assert (mine.vertex_count, mine.triangle_count, mine.closed) == (
        ref.vertex_count, ref.triangle_count, True)
    g = parametric.grid(EGG)
    i, j = np.divmod(g.sample, 65)
    u, v = g.u[i], g.v[j]
    assert np.abs(mine.positions - egg.position(u, v)).max() < 1e-12
    assert angles(mine.normals, egg.normal(u, v)).max() < 1e-14  # the poles' limits too


@pytest.mark.parametrize("shape", [EGG, TORUS])
def test_closed_surfaces_are_watertight_and_face_outward(shape):
    m = build(shape, np.float64)
    assert m.closed
    faces = m.face_normals()
    assert (np.einsum("ij,ij->i", faces, m.normals[m.triangles[:, 0]]) > 0.9).all()
    edges = np.sort(np.concatenate([m.triangles[:, [0, 1]], m.triangles[:, [1, 2]],
                                    m.triangles[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()


def test_the_torus_cross_product_points_in_and_is_flipped():
    m = build(TORUS, np.float64)
    p = m.positions
    ring = p * [1, 0, 1] * (3 / np.hypot(p[:, 0], p[:, 2]))[:, None]
    assert np.einsum("ij,ij->i", m.normals, p - ring).min() > 1 - 1e-12
    assert m.vertex_count == 48 * 24 <= TORUS.vertex_count()


def test_given_normals_are_drawn_as_given_zero_included():
    shape = Parametric(x=EGG.x, y=EGG.y, z=EGG.z, grid=(8, 8), normals="given",
                  normal=("u - 0.5", "0", "0"))
    m = build(shape, np.float64)
    lengths = np.linalg.norm(m.normals, axis=1)
    assert set(np.round(lengths, 12)) == {0.0, 1.0}
    assert m.closed  # the winding is the geometry's, whatever the normals say


def test_an_open_sheet_keeps_its_parametrisation_and_is_not_closed():
    m = build(Parametric(x="u", y="0", z="v", grid=(3, 2)), np.float64)
    assert not m.closed and m.vertex_count == 12 and m.triangle_count == 12
    assert np.allclose(m.normals, [0, -1, 0])  # r_u x r_v = x x z = -y
