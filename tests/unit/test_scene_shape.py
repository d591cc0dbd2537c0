"""The kinds of shape and their registry: each kind's vertex count (the budget's, from its
fields) against what it builds, its live resizing, its coarse stand-in for bounds, its files."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from eggscene.geometry import build
from eggscene.geometry.bounds import coarse_box
from eggscene.scene import Egg, MeshFile, Parametric, Shape, Teapot
from eggscene.scene.node import NODE
from eggscene.scene.shapes import SHAPES, TABLES


@pytest.mark.parametrize("normals", ["analytic", "faceted", "none"])
@pytest.mark.parametrize("resolution", [4, 6, 64])
def test_the_eggs_count_is_exact(resolution: int, normals: str):
    shape = Egg(resolution, normals)
    assert shape.vertex_count() == build(shape).vertex_count


@pytest.mark.parametrize("normals", ["analytic", "faceted"])
@pytest.mark.parametrize("resolution", [2, 3, 8])
def test_the_teapots_count_bounds_what_it_builds(resolution: int, normals: str):
    shape = Teapot(resolution, normals)
    # an upper bound: welding (and, faceted, dropping the collapsed corners' triangles)
    # only removes vertices; at the default resolution and above it is within 30 %
    built = build(shape).vertex_count
    assert built <= shape.vertex_count()
    if resolution >= 8:
        assert shape.vertex_count() <= 1.3 * built


TORUS = Parametric(x="(3 + cos(2*pi*v)) * cos(2*pi*u)", y="sin(2*pi*v)",
                   z="(3 + cos(2*pi*v)) * sin(2*pi*u)", grid=(12, 8))  # fmt: skip


@pytest.mark.parametrize("normals", ["derived", "faceted"])
def test_a_parametric_count_bounds_what_it_builds(normals: str):
    shape = dataclasses.replace(TORUS, normals=normals)
    built = build(shape).vertex_count
    assert built <= shape.vertex_count()
    assert built == shape.vertex_count() if normals == "faceted" else built == 12 * 8


def test_the_registry_names_each_kind_once_and_the_objects_take_them_all():
    assert [t.cls.kind for t in TABLES] == list(SHAPES) and len(set(SHAPES)) == len(SHAPES)
    assert all(issubclass(t.cls, Shape) for t in TABLES)
    assert NODE.field("shape").kind.options == SHAPES
    built_in = ("egg", "teapot", "parametric", "mesh")  # the reference's order
    assert [k for k in SHAPES if k in built_in] == list(built_in)


def test_plus_and_minus_resize_the_resizable_kinds_within_their_limits():
    resizable = [t for t in TABLES if t.cls.resizable]
    assert {t.name for t in resizable} >= {"egg", "teapot"}
    assert not {"parametric", "mesh"} & {t.name for t in resizable}
    for table in resizable:  # `+` / `-` change a `resolution` that the table bounds
        low, high = table.cls().resolution_limits()
        assert table.field("resolution").kind.low == low < high
        assert table.cls().resized(100).resolution == high
        assert table.cls().resized(-100).resolution == low
    assert Egg(128).resized(1) == Egg(256) and Egg(2048).resized(1) == Egg(2048)
    assert Egg(12).resized(-2) == Egg(4) and Egg(6, "faceted").resized(-1) == Egg(4, "faceted")
    assert Teapot(8, size=2.0).resized(-1) == Teapot(4, size=2.0)
    assert Teapot(3).resized(-5) == Teapot(2) and Teapot(200).resized(1) == Teapot(256)


@pytest.mark.parametrize("shape", [Egg(64), Teapot(8, size=2.0),
                                   dataclasses.replace(TORUS, grid=(64, 64))],
                         ids=["egg", "teapot", "torus"])  # fmt: skip
def test_the_coarse_stand_in_bounds_the_shape_closely(shape):
    fine = build(shape).positions
    low, high = coarse_box(shape)
    extent = float(np.max(fine.max(axis=0) - fine.min(axis=0)))
    assert np.allclose(low, fine.min(axis=0), atol=0.05 * extent)
    assert np.allclose(high, fine.max(axis=0), atol=0.05 * extent)
    assert shape.coarse().vertex_count() < shape.vertex_count()


def test_only_a_mesh_is_built_from_a_file_that_reload_watches():
    assert MeshFile(file="/scenes/bunny.obj").files() == ("/scenes/bunny.obj",)
    assert Egg().files() == Teapot().files() == TORUS.files() == ()
