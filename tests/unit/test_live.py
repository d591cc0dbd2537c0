"""The keys' live changes to the scene (G, M, + / -), without a window."""

from __future__ import annotations

from pathlib import Path

from eggscene.app.live import Live, resolutions
from eggscene.config.loader import load_scene
from eggscene.scene import Egg, Teapot

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def _egg(scene) -> int:
    return next(item.node.shape.resolution for item in scene.draw_items())


def test_g_cycles_the_shading_and_m_toggles_the_model():
    scene = load_scene(SCENES / "two_lights.yaml")
    live, seen = Live(), []
    for _ in range(3):
        live = live.next_shading(scene)
        seen.append(live.apply(scene).lighting.shading)
    assert seen == ["gouraud", "flat", "phong"]
    assert live.apply(scene) == scene  # three presses: the file's scene again
    assert live.other_model(scene).apply(scene).lighting.model == "blinn"
    assert live.other_model(scene).other_model(scene).apply(scene) == scene


def test_plus_and_minus_double_and_halve_within_the_limits():
    scene = load_scene(SCENES / "two_lights.yaml")  # egg 128
    assert Egg().resolution_limits() == (4, 2048) and Teapot().resolution_limits() == (2, 256)
    live = Live()
    for expected in (256, 512, 1024, 2048, 2048):
        live = live.resolution(scene, 2)
        assert _egg(live.apply(scene)) == expected
    assert live.steps == 4, "a press past the limit is not counted"
    assert _egg(live.resolution(scene, -2).apply(scene)) == 1024
    live = Live()
    for _ in range(10):
        live = live.resolution(scene, -2)
    assert _egg(live.apply(scene)) == 4 and live.steps == -5
    assert resolutions(live.apply(scene)) == ["egg 4 (4-2048)"]


def test_the_teapot_and_odd_halves():
    scene = load_scene(SCENES / "teapot.yaml")
    teapot = next(item.node.shape for item in scene.draw_items())
    doubled = Live().resolution(scene, 2).apply(scene)
    assert next(i.node.shape.resolution for i in doubled.draw_items()) == min(
        2 * teapot.resolution, 256
    )
    odd = load_scene(SCENES / "two_lights.yaml", ["objects.egg.resolution=6"])
    assert _egg(Live().resolution(odd, -2).apply(odd)) % 2 == 0  # 3 -> an even egg


def test_x_lights_every_shape_with_no_normals_and_back():
    scene = load_scene(str(Path(__file__).resolve().parents[2] / "scenes" / "egg_parametric.yaml"))
    off = Live().other_normals()
    assert [i.node.shape.normals for i in off.apply(scene).draw_items()] == ["none"]
    assert off.other_normals() == Live()
    assert [i.node.shape.normals for i in off.other_normals().apply(scene).draw_items()] == [
        "derived"]
