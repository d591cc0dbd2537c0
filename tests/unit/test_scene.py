"""The frozen scene model: transforms of the scene graph, spin, lights' world positions."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from eggscene.scene import Attenuation, Egg, Light, Node, Orbit, Rotation, Scene, Spin

EGG = Egg(16)


def test_node_transform_is_translate_rotate_spin_scale():
    node = Node(
        "n",
        EGG,
        position=(1, 2, 3),
        rotation=Rotation((0, 0, 1), math.pi / 2),
        scale=(2, 2, 2),
        spin=Spin((0, 0, 1), math.pi / 2),
    )
    m = node.local_matrix(time=1.0)  # rotation + one second of spin: 180 degrees about z
    assert (m @ [1, 0, 0, 1])[:3] == pytest.approx([-1, 2, 3])


def test_spin_at_time_zero_is_identity():
    node = Node("n", EGG, spin=Spin((0, 1, 0), 1.0))
    assert np.allclose(node.local_matrix(0.0), np.eye(4))


def test_a_tiny_rotation_or_spin_axis_turns_like_its_unit_axis():
    # [1e-300, 0, 0] passes "not zero" but its norm underflowed: NaN, and the egg vanished.
    tiny = Node("n", EGG, rotation=Rotation((1e-300, 0, 0), 0.5), spin=Spin((0, 0, 1e-300), 1))
    unit = Node("n", EGG, rotation=Rotation((1, 0, 0), 0.5), spin=Spin((0, 0, 1), 1))
    assert np.allclose(tiny.local_matrix(time=0.7), unit.local_matrix(time=0.7))


def test_draw_items_only_shapes_and_shapes_deduplicated():
    scene = Scene("s", objects=(Node("g", children=(Node("a", EGG), Node("b", EGG))),))
    assert [i.node.name for i in scene.draw_items()] == ["a", "b"]
    assert scene.shapes() == {EGG}


def test_light_world_position_and_enabled():
    fixed = Light("f", position=(1, 2, 3))
    orbiting = Light("o", orbit=Orbit(5, 0, 0), position=None, enabled=False)
    assert fixed.world_position() == pytest.approx([1, 2, 3])
    assert orbiting.world_position() == pytest.approx([5, 0, 0])
    assert Scene("s", lights=(fixed, orbiting)).enabled_lights == (fixed,)


def test_attenuation_is_none_only_for_one_zero_zero():
    assert Attenuation().is_none and not Attenuation(1, 0.05, 0).is_none


def test_a_field_of_view_too_narrow_for_float32_is_refused():
    from eggscene import SceneError, load_scene_text
    from eggscene.scene.camera import MIN_FOV_Y

    # a pixel of an 8192-pixel image at the narrowest field of view: twice float32's epsilon
    assert math.radians(MIN_FOV_Y) / 8192 >= 2 * 2**-23
    for fov in ("1e-10", "1e-320", "0.1"):
        with pytest.raises(SceneError, match=r"camera.fov_y: .* is out of range"):
            load_scene_text(f"camera: {{fov_y: {fov}}}\nlights: []\n", "s.yaml")
    scene = load_scene_text(f"camera: {{fov_y: {MIN_FOV_Y}}}\nlights: []\n", "s.yaml")
    assert scene.camera.fov_y == pytest.approx(math.radians(MIN_FOV_Y))


def test_turn_seconds_is_when_every_spin_and_orbit_is_back_where_it_started():
    from eggscene.config.loader import load_scene as _load
    from eggscene.config.loader import load_scene_text

    root = Path(__file__).resolve().parents[2] / "scenes"
    assert _load(root / "egg_yellow.yaml").turn_seconds() == pytest.approx(12)  # 30 deg/s
    assert _load(root / "teapot.yaml").turn_seconds() is None  # nothing moves
    both = load_scene_text(
        "objects: [{shape: egg, spin: {speed: 40}}]\n"
        "lights: [{orbit: {radius: 10, speed: {azimuth: 60, elevation: -90}}}]\n")
    assert both.turn_seconds() == pytest.approx(36)  # gcd(40, 60, 90) = 10 deg/s
