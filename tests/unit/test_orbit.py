"""Light and camera orbits: the exercise's sphere formula and the drag controller."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from eggscene.app.orbit import OrbitController
from eggscene.geometry.orbit import orbit_position, wrap

angles = st.floats(-20, 20, allow_nan=False)


def test_formula_at_the_axes():
    assert orbit_position(2, 0, 0) == pytest.approx([2, 0, 0])
    assert orbit_position(2, math.pi / 2, 0) == pytest.approx([0, 0, 2])
    assert orbit_position(2, 0.3, math.pi / 2) == pytest.approx([0, 2, 0])
    assert orbit_position(1, 0, 0, (1, 2, 3)) == pytest.approx([2, 2, 3])


@given(st.floats(1e-3, 1e6), angles, angles)
def test_point_stays_on_its_sphere(radius: float, az: float, el: float):
    assert np.linalg.norm(orbit_position(radius, az, el)) == pytest.approx(radius, rel=1e-12)


def test_drag_is_proportional():
    c = OrbitController(10, 0.0, 0.0, radians_per_pixel=math.radians(0.5))
    c.drag(10, 0)
    assert c.azimuth == pytest.approx(math.radians(5)) and c.elevation == 0
    c.drag(0, 4)
    assert c.elevation == pytest.approx(math.radians(2))
    c.drag(-20, -8)
    assert c.azimuth == pytest.approx(math.radians(355)) and c.elevation == pytest.approx(
        math.radians(358)
    )


def test_angles_wrap_and_elevation_goes_over_the_pole():
    c = OrbitController(1, 0.0, math.radians(80), radians_per_pixel=math.radians(1))
    c.drag(0, 20)  # 100 degrees: past the north pole, onto the far side
    assert c.elevation == pytest.approx(math.radians(100))
    x, y, _ = c.position()
    assert y == pytest.approx(math.sin(math.radians(100))) and x < 0
    c.drag(0, 300)
    assert 0 <= c.elevation < 2 * math.pi
    assert wrap(-0.1) == pytest.approx(2 * math.pi - 0.1)


def test_reset_and_zoom():
    c = OrbitController(10, 1.0, 0.5, radians_per_pixel=0.01)
    c.drag(50, 50)
    c.zoom(0.1, lo=2, hi=50)
    assert c.radius == 2
    c.reset()
    assert (c.azimuth, c.elevation, c.radius) == (1.0, 0.5, 10)
