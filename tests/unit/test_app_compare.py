"""`eggscene.app.compare`: the sides' viewports, the side a point is on, the HUD's line and
the two-column panel (no GL, no window)."""

from __future__ import annotations

import pytest

from eggscene.app.compare import CompareView, right_live, two_columns
from eggscene.app.controllers import SceneControls, live_scene
from eggscene.config.loader import load_scene


def test_split_gives_each_side_its_half_and_the_left_the_odd_pixel():
    left, right = CompareView(["a=1"]).viewports(401, 200)
    assert (left.x, left.width, left.shown) == (0, 201, (0, 0, 201, 200))
    assert (right.x, right.width, right.shown) == (201, 200, (201, 0, 200, 200))


def test_wipe_draws_both_whole_and_shows_each_on_its_side_of_the_divider():
    view = CompareView(["a=1"])
    view.toggle()
    view.move_divider(100, 400)
    left, right = view.viewports(400, 200)
    assert (left.width, right.width, right.x) == (400, 400, 0)
    assert left.shown == (0, 0, 100, 200) and right.shown == (100, 0, 300, 200)
    view.move_divider(-5, 400)
    assert view.viewports(400, 200)[1].shown == (0, 0, 400, 200)
    view.toggle()
    assert view.mode == "split"


def test_a_point_is_on_its_side_in_that_side_s_pixels_top_left_origin():
    view = CompareView(["a=1"])
    port, pixel = view.at(250, 10, 400, 200)
    assert port.side == "right" and pixel == (50, 189)
    port, pixel = view.at(30, 199, 400, 200)
    assert port.side == "left" and pixel == (30, 0)


def test_the_hud_names_the_overrides_and_the_key():
    view = CompareView(["output.encoding=srgb", "lighting.model=blinn"])
    assert view.hud_line() == "right: output.encoding=srgb, lighting.model=blinn  (C: wipe)"
    view.toggle()
    assert view.hud_line().startswith("right of the divider (C: split): output.encoding=srgb")


def test_an_unknown_mode_is_refused():
    with pytest.raises(ValueError, match="split, wipe"):
        CompareView(["a=1"], mode="overlay")


def test_two_columns_wraps_each_side_to_its_half():
    lines = two_columns(["x" * 30, "short"], ["y" * 5], ("L", "R"), columns=43)
    assert lines[0] == "L" + " " * 22 + "R"
    assert lines[1] == "x" * 20 + "   " + "y" * 5
    assert lines[2] == "  " + "x" * 10
    assert all(len(line) <= 43 for line in lines)


def test_the_right_side_takes_the_window_s_live_lights_and_camera():
    left = load_scene("scenes/two_lights.yaml")
    right = load_scene("scenes/two_lights.yaml", ["lighting.model=blinn"])
    controls = SceneControls.from_scene(left)
    controls.lights["blue"].drag(40, 10)
    controls.camera.drag(15, 0)
    live = right_live(controls, right)
    assert live.lighting.model == "blinn"
    assert live.lights != right.lights  # the drag moved the blue light
    assert live.lights == live_scene(controls).lights  # the same lights as dragged
    assert live.camera == live_scene(controls).camera != right.camera
