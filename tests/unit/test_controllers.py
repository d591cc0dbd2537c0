"""The app's controllers: the camera's orbit around its target, and controls across a reload."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from eggscene.app.controllers import (
    MAX_CAMERA_ELEVATION,
    CameraOrbit,
    SceneControls,
    orbit_angles,
    up_basis,
)
from eggscene.config.loader import load_scene, load_scene_text
from eggscene.geometry.orbit import orbit_position

TWO_LIGHTS = Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml"


def camera_scene(eye: str = "[0, 0, 20]", up: str = "[0, 1, 0]", target: str = "[0, 0, 0]"):
    return load_scene_text(
        f"""
camera: {{eye: {eye}, target: {target}, up: {up}, near: 2, far: 50,
          control: {{button: middle, degrees_per_pixel: 0.25}}}}
objects: [{{name: egg, shape: egg}}]
lights: [{{name: key, position: [0, 0, 10]}}]
"""
    )


@given(
    st.floats(1e-3, 1e4),
    st.floats(0, 2 * math.pi, exclude_max=True),
    st.floats(-math.pi / 2 + 1e-6, math.pi / 2 - 1e-6),
)
def test_orbit_angles_invert_the_orbit_formula(radius: float, azimuth: float, elevation: float):
    r, az, el = orbit_angles(orbit_position(radius, azimuth, elevation))
    assert r == pytest.approx(radius, rel=1e-12)
    assert el == pytest.approx(elevation, abs=1e-9)
    if math.cos(elevation) > 1e-6:  # the azimuth of a pole is anything
        assert math.cos(az - azimuth) == pytest.approx(1, abs=1e-9)


def test_orbit_angles_of_zero_is_an_error():
    with pytest.raises(ValueError):
        orbit_angles(np.zeros(3))


@pytest.mark.parametrize("up", [(0, 1, 0), (0, 0, 1), (1, 0, 0), (1, 2, 3)])
def test_up_basis_is_a_rotation_with_up_as_y(up):
    b = up_basis(up)
    assert b.T @ b == pytest.approx(np.eye(3), abs=1e-12)
    assert np.linalg.det(b) == pytest.approx(1)
    assert b[:, 1] == pytest.approx(np.asarray(up) / np.linalg.norm(up))


def test_up_y_basis_is_the_identity():
    assert up_basis((0, 1, 0)) == pytest.approx(np.eye(3))


@pytest.mark.parametrize(
    ("eye", "up", "target"),
    [("[0, 0, 20]", "[0, 1, 0]", "[0, 0, 0]"), ("[3, -4, 12]", "[0, 0, 1]", "[1, 1, 1]")],
)
def test_an_untouched_camera_is_the_files(eye: str, up: str, target: str):
    scene = camera_scene(eye, up, target)
    camera = CameraOrbit(scene.camera)
    assert camera.eye() == pytest.approx(scene.camera.eye, abs=1e-12)
    assert camera.view_matrix() == pytest.approx(scene.camera.view_matrix(), abs=1e-12)
    assert camera.projection_matrix(1.5) == pytest.approx(scene.camera.projection_matrix(1.5))


def test_camera_drag_is_proportional_and_keeps_the_distance():
    camera = CameraOrbit(camera_scene().camera)
    az, el, r = camera.angles()
    camera.drag(20, 0)
    assert camera.angles()[0] == pytest.approx(az + math.radians(5))
    camera.drag(0, -8)  # the pointer down: the camera goes up (grab the scene, pull down)
    assert camera.angles()[1] == pytest.approx(el + math.radians(2))
    assert np.linalg.norm(camera.eye()) == pytest.approx(r)
    camera.reset()
    assert camera.eye() == pytest.approx([0, 0, 20], abs=1e-12)


@pytest.mark.parametrize(
    ("eye", "up"),
    [
        ("[0, 0, 20]", "[0, 1e-300, 0]"),
        ("[1e300, 0, 1e300]", "[0, 1, 0]"),
        ("[0, 0, 1e-200]", "[0, 1e300, 0]"),
    ],
)
def test_a_camera_of_any_scale_orbits_without_nan(eye: str, up: str):
    """The loader accepts eye and up of any finite length; the orbit's frame and angles
    must too (a naive norm over- or underflows to NaN)."""
    scene = camera_scene(eye, up)
    camera = CameraOrbit(scene.camera)
    size = math.hypot(*scene.camera.eye)
    assert camera.eye() == pytest.approx(scene.camera.eye, abs=1e-12 * size)
    camera.drag(40, 12)
    view = camera.view_matrix()
    assert np.isfinite(camera.eye()).all() and np.isfinite(view).all()
    assert math.hypot(*camera.eye()) == pytest.approx(size)


def test_dragging_right_turns_the_scene_right():
    """The camera goes round to the scene's left: the point in front turns to the right."""
    camera = CameraOrbit(camera_scene().camera)
    camera.drag(40, 0)
    front = camera.view_matrix() @ [0, 0, 5, 1]  # eye space
    assert front[0] > 0


def test_camera_elevation_stops_short_of_the_poles():
    camera = CameraOrbit(camera_scene().camera)
    for dy in (-10_000, 10_000):
        camera.drag(0, dy)
        el = camera.angles()[1]
        assert abs(el) == pytest.approx(MAX_CAMERA_ELEVATION)
        view = camera.view_matrix()
        assert np.isfinite(view).all()
        assert view[1, :3] @ [0, 1, 0] > 0  # the picture's up is still the world's up side


@pytest.mark.parametrize("sign", [1, -1])
def test_a_file_eye_nearer_the_pole_does_not_jump_on_the_first_drag(sign: int):
    """An eye 89.9 degrees up (or down) is the file's choice: a drag further towards the
    pole leaves it there, a drag away from it moves it smoothly, never snapping to 89."""
    eye = f"[0, {sign * 20 * math.sin(math.radians(89.9))}, {20 * math.cos(math.radians(89.9))}]"
    camera = CameraOrbit(camera_scene(eye).camera)
    start = camera.angles()[1]
    assert abs(start) == pytest.approx(math.radians(89.9))
    # The pointer down (dy < 0) raises the camera: towards the pole, 1 degree at 0.25
    # degrees per pixel.
    camera.drag(0, -sign * 4)
    assert camera.angles()[1] == pytest.approx(start)
    camera.drag(0, sign * 4)  # away from it: 1 degree, from where it was
    assert camera.angles()[1] == pytest.approx(start - sign * math.radians(1))
    camera.drag(0, sign * 40)
    assert abs(camera.angles()[1]) == pytest.approx(math.radians(89.9 - 11))


def test_zoom_stays_between_near_and_far():
    camera = CameraOrbit(camera_scene().camera)
    camera.zoom(1)
    assert camera.angles()[2] == pytest.approx(18)
    camera.zoom(-1)
    assert camera.angles()[2] == pytest.approx(20)
    camera.zoom(1000)
    assert camera.angles()[2] == 2  # near
    camera.zoom(-1000)
    assert camera.angles()[2] == 50  # far


def test_controls_of_two_lights():
    scene = load_scene(TWO_LIGHTS)
    controls = SceneControls.from_scene(scene)
    assert set(controls.lights) == {"blue", "yellow"}
    for light in scene.lights:
        assert controls.light_positions()[light.name] == pytest.approx(light.world_position())
    blue = controls.lights["blue"]
    assert blue.radians_per_pixel == pytest.approx(math.radians(0.5))
    blue.drag(10, 10)
    controls.camera.drag(10, 10)
    controls.reset()
    assert controls.light_positions()["blue"] == pytest.approx(scene.lights[0].world_position())
    assert controls.camera.eye() == pytest.approx([0, 0, 20])


def test_fixed_lights_get_no_controller():
    controls = SceneControls.from_scene(camera_scene())
    assert controls.lights == {}


def lights_scene(blue_azimuth: float = 45, green: bool = False, radius: float = 10) -> str:
    green_light = "  - {name: green, orbit: {radius: 5}}\n" if green else ""
    return load_scene_text(
        f"""
objects: [{{name: egg, shape: egg}}]
camera: {{eye: [0, 0, 20], control: {{button: middle}}}}
lights:
  - {{name: blue, orbit: {{radius: {radius}, azimuth: {blue_azimuth}, elevation: 20}},
     control: {{button: left}}}}
  - {{name: yellow, orbit: {{radius: 12, azimuth: 200}}, control: {{button: right}}}}
{green_light}"""
    )


def test_reload_keeps_what_was_dragged():
    controls = SceneControls.from_scene(lights_scene())
    controls.lights["blue"].drag(40, 20)
    controls.camera.drag(30, 0)
    dragged = controls.lights["blue"].azimuth, controls.lights["blue"].elevation
    camera = controls.camera.eye()
    again = controls.reloaded(lights_scene(green=True))
    assert (again.lights["blue"].azimuth, again.lights["blue"].elevation) == dragged
    assert again.camera.eye() == pytest.approx(camera)
    assert again.lights["green"].position() == pytest.approx([5, 0, 0])  # new: the file's
    again.reset()  # to the new file's values
    assert again.lights["blue"].azimuth == pytest.approx(math.radians(45))


def test_reload_applies_what_was_edited():
    controls = SceneControls.from_scene(lights_scene())
    controls.lights["blue"].drag(40, 20)
    elevation = controls.lights["blue"].elevation
    again = controls.reloaded(lights_scene(blue_azimuth=90, radius=7))
    blue = again.lights["blue"]
    assert blue.azimuth == pytest.approx(math.radians(90))  # edited in the file
    assert blue.radius == 7  # edited
    assert blue.elevation == elevation  # dragged, not edited: kept


def test_reload_drops_lights_that_are_gone():
    controls = SceneControls.from_scene(lights_scene(green=True))
    again = controls.reloaded(lights_scene())
    assert set(again.lights) == {"blue", "yellow"}


def test_reload_with_a_new_eye_moves_the_camera():
    controls = SceneControls.from_scene(camera_scene())
    controls.camera.drag(100, 0)
    again = controls.reloaded(camera_scene(eye="[0, 0, 10]"))
    assert again.camera.eye() == pytest.approx([0, 0, 10], abs=1e-12)
