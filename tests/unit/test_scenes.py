"""Every file in scenes/ loads, and the seed scenes carry the exercise's values."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from eggscene import load_scene
from eggscene.scene import Attenuation

SCENES = Path(__file__).parents[2] / "scenes"
EXERCISE_ATTENUATION = Attenuation(1, 0.05, 0.001)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.yaml")), ids=lambda p: p.name)
def test_scene_file_loads_and_has_a_comment(path: Path):
    scene = load_scene(path)
    assert scene.objects and scene.lights
    assert path.read_text().startswith("# "), "each scene starts with a comment saying what it is"
    assert path.name in (SCENES / "README.md").read_text()


def test_fig1_teapot_has_the_exercise_material_and_light():
    scene = load_scene(SCENES / "teapot.yaml")
    (teapot,) = scene.objects
    assert teapot.shape.kind == "teapot"
    m = teapot.material
    assert m.ambient == m.diffuse == m.specular == (1, 1, 1) and m.shininess == 20
    (light,) = scene.lights
    assert light.position == (0, 0, 10)
    assert light.ambient == (0.1, 0.1, 0.1) and light.diffuse == light.specular == (1, 1, 1)
    assert light.attenuation == EXERCISE_ATTENUATION


def test_fig3_egg_has_no_normals():
    (egg,) = load_scene(SCENES / "egg_no_normals.yaml").objects
    assert egg.shape.kind == "egg" and egg.shape.normals == "none"


def test_fig4_egg_spins_under_one_yellow_light():
    scene = load_scene(SCENES / "egg_yellow.yaml")
    (light,) = scene.lights
    assert light.diffuse == (1, 1, 0)
    (spinner,) = scene.objects
    assert spinner.spin is not None and spinner.spin.speed > 0
    assert spinner.children[0].shape.normals == "analytic"


def test_task2_two_lights_bound_to_left_and_right():
    scene = load_scene(SCENES / "two_lights.yaml")
    blue, yellow = scene.lights
    assert (blue.diffuse, blue.control.button) == ((0, 0, 1), "left")
    assert (yellow.diffuse, yellow.control.button) == ((1, 1, 0), "right")
    assert blue.orbit.radius != yellow.orbit.radius
    assert blue.orbit.azimuth == pytest.approx(math.radians(45))
