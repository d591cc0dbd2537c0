"""The HUD's text: what it says about the lights, the frame and the bindings."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from eggscene.app.controllers import SceneControls
from eggscene.app.hud import (
    View,
    default_hud,
    degrees,
    hud_lines,
    next_hud,
    pack,
    signed_degrees,
    wrap,
)
from eggscene.app.input import InputMap
from eggscene.config.loader import load_scene, load_scene_text

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.fixture
def controls() -> SceneControls:
    return SceneControls.from_scene(load_scene(SCENES / "two_lights.yaml"))


def lines_of(controls: SceneControls, **kwargs) -> list[str]:
    args = {"frame_seconds": 0.02, "view": View(), "columns": 80, **kwargs}
    return hud_lines(controls, bindings=InputMap(controls).describe(), **args)


def test_title_lights_and_camera_in_degrees(controls: SceneControls):
    lines = lines_of(controls)
    assert lines[0] == "Egg lit by two coloured lights"
    assert lines[1] == "blue    az   45.0°  el   20.0°  r 10.00  point"
    assert lines[2] == "yellow  az  200.0°  el  -10.0°  r 12.00  point"
    assert lines[3] == "camera  az   90.0°  el    0.0°  r 20.00"


def test_the_hud_follows_a_drag(controls: SceneControls):
    # The blue light is in front: dragged left it goes left on screen, its azimuth 45 + 50.
    InputMap(controls).drag(-100, 0, ["left"])
    controls.lights["yellow"].zoom(0.5)
    lines = lines_of(controls)
    assert lines[1].startswith("blue    az   95.0°  el   20.0°")
    assert lines[2].endswith("r 6.00  point")


def test_frame_time_and_state(controls: SceneControls):
    assert "frame 20.0 ms (50 fps)  fill" in lines_of(controls)
    assert "frame --  line, paused" in lines_of(
        controls, frame_seconds=None, view=View(paused=True, polygon_mode="line")
    )


def test_bindings_and_every_key_are_listed(controls: SceneControls):
    text = "\n".join(lines_of(controls))
    expected = [
        *("left drag: blue light", "right drag: yellow light", "middle drag: camera"),
        *("scroll: zoom", "R reset", "Space pause", "H HUD", "L markers", "N normals"),
        *("W wireframe", "P points", "F filled", "S screenshot", "Esc quit"),
    ]
    assert [e for e in expected if e not in text] == []


@pytest.mark.parametrize("columns", [30, 48, 100])
def test_bindings_and_keys_fit_the_width(controls: SceneControls, columns: int):
    lines = lines_of(controls, columns=columns)
    tail = lines[lines.index("") + 1 :]
    assert all(len(line) <= columns for line in tail)
    assert len(tail) >= (6 if columns < 40 else 2)


def test_a_fixed_light_says_where_it_is():
    controls = SceneControls.from_scene(load_scene(SCENES / "teapot.yaml"))
    assert any("fixed at (0, 0, 10)" in line for line in lines_of(controls))


def test_degrees():
    assert degrees(-math.pi / 2) == pytest.approx(270)
    assert signed_degrees(math.radians(350)) == pytest.approx(-10)
    assert signed_degrees(math.pi) == pytest.approx(180)


def test_pack_and_wrap():
    assert pack(["aa", "bb", "cc"], 6) == ["aa  bb", "cc"]
    assert pack(["a" * 10, "b"], 4) == ["a" * 10, "b"]
    path = "/tmp/" + "x" * 50 + "/s.yaml:3:5: lights[0].colr: unknown key"
    wrapped = wrap(f"heading\n{path}", 20).splitlines()
    assert wrapped[0] == "heading"
    assert all(len(line) <= 20 for line in wrapped)
    assert "".join(wrapped[1:]).replace(" ", "") == path.replace(" ", "")


def test_short_light_names_line_up_with_the_camera():
    scene = load_scene_text(
        "lights: [{name: a, orbit: {radius: 5}}, {name: bb, position: [0, 0, 1]}]"
    )
    lines = lines_of(SceneControls.from_scene(scene))
    assert lines[1].index("az") == lines[3].index("az")
    assert lines[2].startswith("bb      fixed at")


def test_each_light_says_its_type():
    scene = load_scene(SCENES / "three_light_types.yaml")
    lines = lines_of(SceneControls.from_scene(scene))
    assert lines[1].startswith("lamp    az  150.0°") and lines[1].endswith("  point")
    assert lines[2].startswith("sky     az   40.0°") and lines[2].endswith("  directional")
    assert lines[3].startswith("spot    az  110.0°") and lines[3].endswith("  spot")
    fixed = load_scene_text(
        "lights: [{name: sun, type: directional, direction: [0, -2, 0]}]\n"
        "objects: [{name: egg, shape: egg}]"
    )
    assert lines_of(SceneControls.from_scene(fixed))[1] == (
        "sun     towards (0.00, -1.00, 0.00)  directional"
    )


def test_the_drawing_state_is_shown(controls: SceneControls):
    assert "shading phong  model phong  egg 128 (4-2048)" in lines_of(controls)


def test_compact_is_title_frame_and_the_dragged_light(controls: SceneControls):
    compact = View(hud="compact")
    assert lines_of(controls, view=compact) == [
        "Egg lit by two coloured lights",
        "frame 20.0 ms (50 fps)",
    ]
    dragged = lines_of(controls, view=compact, dragging=["yellow"])
    assert dragged[2].startswith("yellow  az  200.0°")
    assert len(dragged) == 3
    assert lines_of(controls, view=View(hud="off")) == []


def test_small_windows_open_compact_and_h_cycles():
    assert default_hud(400, 300) == "compact" and default_hud(800, 800) == "full"
    assert [next_hud(m) for m in ("full", "compact", "off")] == ["compact", "off", "full"]


def test_a_scene_without_a_light_binding_says_how_to_add_one():
    controls = SceneControls.from_scene(load_scene(SCENES / "teapot.yaml"))
    text = "\n".join(lines_of(controls))
    assert "no light has a mouse binding: give an orbit light control: {button: left}" in text


def test_the_text_scale_follows_the_display_within_bounds():
    from eggscene.app.hud import text_scale

    assert [text_scale(s) for s in (0.5, 1.0, 1.5, 2.0, 10.0)] == [1.0, 1.0, 1.5, 2.0, 4.0]
