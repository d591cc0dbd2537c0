"""Shape.vertex_count: the budget's count, from the shape's fields, against what build gives."""

from __future__ import annotations

import pytest

from eggscene.geometry import build
from eggscene.scene import Egg, Teapot


@pytest.mark.parametrize("normals", ["analytic", "faceted", "none"])
@pytest.mark.parametrize("resolution", [4, 6, 64])
def test_the_eggs_count_is_exact(resolution: int, normals: str):
    shape = Egg( resolution, normals)
    assert shape.vertex_count() == build(shape).vertex_count


@pytest.mark.parametrize("normals", ["analytic", "faceted"])
@pytest.mark.parametrize("resolution", [2, 3, 8])
def test_the_teapots_count_bounds_what_it_builds(resolution: int, normals: str):
    shape = Teapot( resolution, normals)
    # an upper bound: welding (and, faceted, dropping the collapsed corners' triangles)
    # only removes vertices; at the default resolution and above it is within 30 %
    built = build(shape).vertex_count
    assert built <= shape.vertex_count()
    if resolution >= 8:
        assert shape.vertex_count() <= 1.3 * built
