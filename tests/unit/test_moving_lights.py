"""`lights[].orbit.speed`: at time t a light is where azimuth + speed * t and elevation +
speed * t put it, in the scene, the CPU reference and the window's controllers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eggscene.app.controllers import SceneControls
from eggscene.config.loader import load_scene_text
from eggscene.cpu import reference
from eggscene.geometry.orbit import orbit_position

TEXT = """
objects: [{shape: egg, resolution: 16}]
lights:
  - name: blue
    orbit: {radius: 10, azimuth: 45, elevation: 20, speed: {azimuth: 30, elevation: -10}}
    control: {button: left}
  - {name: still, position: [1, 2, 3]}
"""


def test_speed_is_read_in_degrees_per_second():
    light = load_scene_text(TEXT).lights[0]
    assert light.orbit.speed.azimuth == pytest.approx(math.radians(30))
    assert light.orbit.speed.elevation == pytest.approx(math.radians(-10))


def test_at_time_t_the_light_is_at_the_moved_angles():
    light = load_scene_text(TEXT).lights[0]
    want = orbit_position(10, math.radians(45) + math.radians(30) * 1.5,
                          math.radians(20) + math.radians(-10) * 1.5)  # fmt: skip
    assert light.world_position(1.5) == pytest.approx(want, abs=1e-12)
    assert light.world_position() == pytest.approx(
        orbit_position(10, math.radians(45), math.radians(20)), abs=1e-12)


def test_huge_times_are_reduced_exactly_and_stay_finite():
    scene = load_scene_text(TEXT.replace("azimuth: 30", "azimuth: 1e308"))
    assert np.all(np.isfinite(scene.lights[0].world_position(1e308)))


def test_a_light_without_speed_stands_still():
    scene = load_scene_text(TEXT)
    assert scene.lights[1].world_position(7.0) == pytest.approx([1, 2, 3])


def test_the_reference_moves_the_light():
    scene = load_scene_text(TEXT)
    view = scene.camera.view_matrix()
    (moving, _) = reference.eye_lights(scene.lights, view, time=2.0)
    world = scene.lights[0].world_position(2.0)
    assert moving.position == pytest.approx(view[:3, :3] @ world + view[:3, 3])


def test_the_window_controllers_move_with_time_and_a_drag_shifts_the_orbit():
    scene = load_scene_text(TEXT)
    controls = SceneControls.from_scene(scene)
    assert controls.light_positions(2.0)["blue"] == pytest.approx(
        scene.lights[0].world_position(2.0), abs=1e-12)
    controller = controls.lights["blue"]
    controller.drag(10, 0)  # the phase moves; the light keeps its speed from there
    shifted = orbit_position(10, controller.azimuth + math.radians(30) * 2.0,
                             controller.elevation + math.radians(-10) * 2.0)  # fmt: skip
    assert controls.light_positions(2.0)["blue"] == pytest.approx(shifted, abs=1e-12)
    controls.reset()
    assert controls.light_positions(2.0)["blue"] == pytest.approx(
        scene.lights[0].world_position(2.0), abs=1e-12)
