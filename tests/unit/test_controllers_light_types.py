"""Dragging spot and directional lights with the app's controllers, then computing what the
renderer uploads for the dragged place (`shading.lights.eye_geometry`): a spot keeps aiming
at its orbit's centre or its target, a directional orbit light shines from its orbit point
towards the centre. No GL."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.app.controllers import SceneControls
from eggscene.config.loader import load_scene, load_scene_text
from eggscene.shading.lights import eye_geometry

THREE = Path(__file__).resolve().parents[2] / "scenes" / "three_light_types.yaml"
DRAGS = [(0, 0), (40, 0), (0, -55), (130, 70), (-300, 410)]  # pixels, cumulative


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def light(scene, name: str):
    return next(item for item in scene.lights if item.name == name)


def dragged_geometry(scene, name: str):
    """Per drag in `DRAGS`: (the dragged world position, the view, eye_geometry there)."""
    controls = SceneControls.from_scene(scene)
    controls.camera.drag(25, -10)  # the camera off the file's axis, so the view rotates
    view = controls.camera.view_matrix()
    out = []
    for dx, dy in DRAGS:
        controls.lights[name].drag(dx, dy)
        here = controls.light_positions()[name]
        out.append((here, view, eye_geometry(light(scene, name), view, here)))
    return out


def test_a_dragged_spot_keeps_aiming_at_its_orbit_centre():
    scene = load_scene(THREE)
    center = np.asarray(light(scene, "spot").orbit.center, dtype=np.float64)
    axes = []
    for here, view, (position, axis) in dragged_geometry(scene, "spot"):
        here_eye = view[:3, :3] @ here + view[:3, 3]
        center_eye = view[:3, :3] @ center + view[:3, 3]
        assert position[3] == 1.0 and np.allclose(position[:3], here_eye, atol=1e-12)
        assert np.allclose(axis, unit(center_eye - here_eye), atol=1e-12)
        axes.append(axis)
    assert np.ptp(np.array(axes), axis=0).max() > 0.5, "the drags turned the axis"


def test_a_dragged_spot_keeps_aiming_at_its_target():
    scene = load_scene_text(
        """
objects: [{name: egg, shape: egg}]
lights:
  - {name: lamp, type: spot, orbit: {radius: 9, azimuth: 20, elevation: 10, center: [1, 2, 0]},
     spot: {target: [0, 5, -2], cutoff: 15}, control: {button: left}}
"""
    )
    target = np.array([0.0, 5.0, -2.0])
    for here, view, (_position, axis) in dragged_geometry(scene, "lamp"):
        world_axis = view[:3, :3].T @ axis  # the view's rotation undone
        assert np.allclose(world_axis, unit(target - here), atol=1e-12)
        assert not np.allclose(world_axis, unit(np.array([1.0, 2.0, 0.0]) - here), atol=1e-3)


def test_a_dragged_directional_light_shines_from_its_orbit_point_to_the_centre():
    scene = load_scene(THREE)
    sky = light(scene, "sky")
    center = np.asarray(sky.orbit.center, dtype=np.float64)
    seen = []
    for here, view, (position, axis) in dragged_geometry(scene, "sky"):
        assert position[3] == 0.0, "at infinity"
        assert np.allclose(position[:3], view[:3, :3] @ unit(here - center), atol=1e-12)
        assert np.allclose(sky.travel_direction(here), unit(center - here), atol=1e-12)
        assert not axis.any(), "no spot axis"
        seen.append(position[:3])
    assert np.ptp(np.array(seen), axis=0).max() > 0.5, "the direction followed the drags"


@pytest.mark.parametrize("name", ["spot", "sky"])
def test_undragged_the_geometry_is_the_files(name):
    scene = load_scene(THREE)
    controls = SceneControls.from_scene(scene)
    view = controls.camera.view_matrix()
    here = controls.light_positions()[name]
    for got, want in zip(eye_geometry(light(scene, name), view, here),
                         eye_geometry(light(scene, name), view), strict=True):  # fmt: skip
        assert np.allclose(got, want, atol=1e-12)
