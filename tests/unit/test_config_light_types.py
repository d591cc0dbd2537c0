"""Directional and spot lights, two-sided lighting and back materials (format v2): the keys,
their defaults, and a located error for every misuse."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eggscene import SceneError, load_scene_text
from eggscene.scene import Material


def load(text: str):
    return load_scene_text(text + "\nobjects: []\n", name="s.yaml")


def only_problem(text: str) -> str:
    with pytest.raises(SceneError) as info:
        load(text)
    (problem,) = info.value.problems
    return str(problem)


def test_a_directional_light_travels_along_its_direction_and_has_no_place():
    (sun,) = load("lights: [{type: directional, direction: [1, -0.5, -1]}]").lights
    assert sun.type == "directional" and sun.position is None and sun.attenuation.is_none
    assert sun.travel_direction() == pytest.approx(np.array([1, -0.5, -1]) / 1.5)


def test_a_directional_light_defaults_to_opengls_light_from_plus_z():
    (sun,) = load("lights: [{type: directional}]").lights
    assert sun.direction == (0, 0, -1) and sun.travel_direction() == pytest.approx([0, 0, -1])


def test_a_directional_light_on_an_orbit_shines_from_its_point_towards_the_centre():
    (sun,) = load(
        "lights: [{type: directional, orbit: {radius: 5, azimuth: 90, center: [1, 0, 0]},"
        " control: {button: left}}]"
    ).lights
    assert sun.direction is None and sun.control.button == "left"
    assert sun.travel_direction() == pytest.approx([0, 0, -1])
    # dragged elsewhere, its direction follows the point it is dragged to
    assert sun.travel_direction(np.array([1.0, 5.0, 0.0])) == pytest.approx([0, -1, 0])


def test_a_spot_has_opengls_defaults_and_aims_at_the_origin_or_its_orbits_centre():
    fixed, orbiting = load(
        "lights: [{type: spot, position: [0, 8, 0]},"
        " {type: spot, orbit: {radius: 2, center: [0, 1, 0]}}]"
    ).lights
    assert fixed.spot.cutoff == math.pi and fixed.spot.exponent == 0  # GL: no cone
    assert fixed.travel_direction() == pytest.approx([0, -1, 0])
    assert orbiting.travel_direction() == pytest.approx([-1, 0, 0])
    assert orbiting.travel_direction(np.array([0.0, 3.0, 0.0])) == pytest.approx([0, -1, 0])


def test_a_spot_takes_a_direction_or_a_target_a_cutoff_in_degrees_and_an_exponent():
    a, b = load(
        "lights: [{type: spot, position: [0, 8, 2], spot: {direction: [0, -1, -0.2],"
        " cutoff: 20, exponent: 8}}, {type: spot, position: [4, 0, 0],"
        " spot: {target: [0, 0, 0], cutoff: 180}}]"
    ).lights
    assert a.spot.cutoff == pytest.approx(math.radians(20)) and a.spot.exponent == 8
    assert a.travel_direction() == pytest.approx(np.array([0, -1, -0.2]) / math.hypot(1, 0.2))
    assert b.spot.cutoff == pytest.approx(math.pi) and b.travel_direction() == pytest.approx(
        [-1, 0, 0]
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("lights: [{type: directional, attenuation: {linear: 1}}]",
         "s.yaml:1:43: lights[0].attenuation: a directional light has no distance, so no "
         "attenuation"),
        ("lights: [{type: directional, position: [0, 1, 0]}]",
         "s.yaml:1:40: lights[0].position: a directional light has no position"),
        ("lights: [{type: directional, direction: [0, 0, 0]}]",
         "s.yaml:1:41: lights[0].direction: direction must not be zero"),
        ("lights: [{type: directional, direction: [0, 0, 1], orbit: {radius: 1}}]",
         "s.yaml:1:41: lights[0].direction: give either direction or orbit, not both"),
        ("lights: [{direction: [0, 0, 1]}]",
         "s.yaml:1:22: lights[0].direction: a point light takes no direction"),
        ("lights: [{spot: {cutoff: 10}}]",
         "s.yaml:1:17: lights[0].spot: a point light has no spot cone (set type: spot"),
        ("lights: [{type: directional, spot: {cutoff: 10}}]",
         "s.yaml:1:36: lights[0].spot: a directional light has no spot cone"),
        ("lights: [{type: spot, spot: {direction: [0, 0, -1], target: [0, 0, 0]}}]",
         "s.yaml:1:61: lights[0].spot.target: give either direction or target, not both"),
        ("lights: [{type: spot, spot: {cutoff: 90.5}}]",
         "s.yaml:1:38: lights[0].spot.cutoff: 90.5 is out of range (must be >= 0 and <= 90, "
         "or 180)"),
        ("lights: [{type: spot, spot: {cutoff: -1}}]",
         "s.yaml:1:38: lights[0].spot.cutoff: -1 is out of range"),
        ("lights: [{type: spot, spot: {exponent: 129}}]",
         "s.yaml:1:40: lights[0].spot.exponent: 129 is out of range (must be >= 0 and <= 128)"),
        ("lights: [{type: spot, spot: {direction: [0, 0, 0]}}]",
         "s.yaml:1:41: lights[0].spot.direction: direction must not be zero"),
        ("lights: [{type: spot, position: [1, 2, 3], spot: {target: [1, 2, 3]}}]",
         "s.yaml:1:50: lights[0].spot: the spot is at its target, so its cone has no axis"),
        ("lights: [{type: spot, position: [0, 0, 0]}]",
         "s.yaml:1:10: lights[0].spot: the spot is at the origin, where it aims"),
        ("lights: [{type: lamp}]",
         "s.yaml:1:17: lights[0].type: 'lamp' is not allowed (one of: point, directional, spot)"),
    ],
)
def test_each_misuse_is_a_located_error(text: str, expected: str):
    assert only_problem(text).startswith(expected)


def test_two_sided_lighting_and_a_back_material_by_name_or_inline():
    scene = load_scene_text(
        "lighting: {two_sided: true}\nmaterials: {red: {diffuse: [1, 0, 0]}}\n"
        "objects: [{shape: egg, back_material: red}, {shape: egg, back_material: {emission:"
        " [0, 0, 1]}}, {shape: egg}]\nlights: []\n"
    )
    a, b, c = scene.objects
    assert scene.lighting.two_sided and scene.warnings == ()
    assert a.back_material.diffuse == (1, 0, 0) and b.back_material.emission == (0, 0, 1)
    assert c.back_material is None and c.material == Material()
    assert load("lights: []").lighting.two_sided is False


def test_a_back_material_without_two_sided_is_a_warning_and_without_a_shape_an_error():
    scene = load_scene_text("objects: [{shape: egg, back_material: {}}]\nlights: []\n",
                            name="s.yaml")
    assert [str(w) for w in scene.warnings] == [
        "s.yaml:1:39: objects[0].back_material: back_material is used only with "
        "lighting.two_sided (add lighting: {two_sided: true}, or remove it)"
    ]
    with pytest.raises(SceneError) as info:
        load_scene_text("lighting: {two_sided: true}\nobjects: [{back_material: {}}]\nlights: []\n",
                        name="s.yaml")
    (problem,) = info.value.problems
    assert str(problem).startswith("s.yaml:2:27: objects[0].back_material: only a node with a")
