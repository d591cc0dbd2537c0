"""Mouse bindings from the scene, driven by synthetic events (no window, no pyglet)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from eggscene.app.controllers import SceneControls
from eggscene.app.input import (
    ACTIONS,
    CTRL_ACTIONS,
    KEYS,
    NO_LIGHT_BINDING,
    SHIFT_ACTIONS,
    InputMap,
)
from eggscene.config.loader import load_scene, load_scene_text

SCENES = Path(__file__).resolve().parents[2] / "scenes"


@pytest.fixture
def two_lights() -> tuple[SceneControls, InputMap]:
    controls = SceneControls.from_scene(load_scene(SCENES / "two_lights.yaml"))
    return controls, InputMap(controls)


def angles(controls: SceneControls, name: str) -> tuple[float, float]:
    c = controls.lights[name]
    return c.azimuth, c.elevation


def test_two_lights_binds_left_blue_right_yellow_middle_camera(two_lights):
    controls, inputs = two_lights
    assert inputs.bindings["left"].controller is controls.lights["blue"]
    assert inputs.bindings["right"].controller is controls.lights["yellow"]
    assert inputs.bindings["middle"].controller is controls.camera
    assert inputs.describe() == [
        "left drag: blue light",
        "middle drag: camera",
        "right drag: yellow light",
        "Shift+middle drag: pan",
        "scroll: zoom",
    ]


def test_left_drag_moves_blue_in_proportion_and_not_yellow(two_lights):
    controls, inputs = two_lights
    yellow = angles(controls, "yellow")
    camera = controls.camera.eye()
    assert inputs.drag(30, 0, ["left"])
    # The blue light is in front of the egg (az 45: +z, the camera's side): a drag right
    # moves it right on screen, towards +x, so its azimuth falls.
    assert angles(controls, "blue") == pytest.approx((math.radians(45 - 15), math.radians(20)))
    assert inputs.drag(0, 8, ["left"])  # y up: the light goes up
    assert angles(controls, "blue") == pytest.approx((math.radians(30), math.radians(24)))
    assert angles(controls, "yellow") == yellow
    assert controls.camera.eye() == pytest.approx(camera)


def test_right_drag_moves_yellow_only(two_lights):
    controls, inputs = two_lights
    blue = angles(controls, "blue")
    inputs.drag(-40, 0, ["right"])
    assert angles(controls, "yellow")[0] == pytest.approx(math.radians(180))
    assert angles(controls, "blue") == blue


def test_a_drag_of_n_small_steps_is_one_big_step(two_lights):
    controls, inputs = two_lights
    for _ in range(100):
        inputs.drag(1, -1, ["left"])
    stepped = angles(controls, "blue")
    controls.reset()
    inputs.drag(100, -100, ["left"])
    assert stepped == pytest.approx(angles(controls, "blue"))


def test_angles_wrap_around(two_lights):
    controls, inputs = two_lights
    inputs.drag(720 * 2 + 20, 0, ["left"])  # two turns and 10 degrees (in front: az falls)
    assert angles(controls, "blue")[0] == pytest.approx(math.radians(35))
    inputs.drag(0, 2 * 180, ["left"])  # 180 degrees up: over the pole
    assert angles(controls, "blue")[1] == pytest.approx(math.radians(200))


def test_two_buttons_move_both_and_no_motion_moves_nothing(two_lights):
    controls, inputs = two_lights
    before = angles(controls, "blue"), angles(controls, "yellow")
    assert not inputs.drag(0, 0, ["left", "right"])
    assert (angles(controls, "blue"), angles(controls, "yellow")) == before
    assert inputs.drag(10, 0, ["left", "right"])
    assert angles(controls, "blue") != before[0] and angles(controls, "yellow") != before[1]


def test_middle_drags_the_camera(two_lights):
    controls, inputs = two_lights
    inputs.drag(20, 0, ["middle"])
    assert controls.camera.angles()[0] == pytest.approx(math.radians(90 + 10))
    assert controls.camera.angles()[2] == pytest.approx(20)


def test_scroll_zooms_within_near_and_far(two_lights):
    controls, inputs = two_lights
    assert inputs.scroll(1)
    assert controls.camera.angles()[2] == pytest.approx(18)
    inputs.scroll(500)
    # No nearer than the egg's sphere (centre (0, -5, 0)) plus the near plane's reach.
    closest = controls.camera.closest()
    center, radius = controls.camera.sphere
    assert closest > float(np.linalg.norm(center)) + radius + 1  # near = 1
    assert controls.camera.angles()[2] == pytest.approx(closest)
    inputs.scroll(-500)
    assert controls.camera.angles()[2] == pytest.approx(100)  # far
    assert not inputs.scroll(0)


def test_a_scene_that_binds_no_camera_gets_one_on_the_middle_button():
    """Every scene can be turned and zoomed: teapot.yaml binds nothing, so middle orbits the
    camera and the wheel zooms; left and right stay unbound."""
    scene = load_scene(SCENES / "teapot.yaml")
    controls = SceneControls.from_scene(scene)
    inputs = InputMap(controls)
    angles = controls.camera.angles()
    assert list(inputs.bindings) == ["middle"]
    assert inputs.bindings["middle"].controller is controls.camera
    assert not inputs.drag(10, 10, ["left", "right"])
    assert controls.camera.angles() == pytest.approx(angles)
    assert inputs.drag(20, 0, ["middle"])
    assert controls.camera.angles()[0] == pytest.approx(angles[0] + math.radians(10))
    assert inputs.scroll(3)
    assert inputs.describe() == ["middle drag: camera", "Shift+middle drag: pan", "scroll: zoom",
                                 NO_LIGHT_BINDING]  # fmt: skip


def test_when_every_button_drags_a_light_alt_left_drags_the_camera():
    scene = load_scene(SCENES / "three_light_types.yaml")
    controls = SceneControls.from_scene(scene)
    inputs = InputMap(controls)
    assert {b.light for b in inputs.bindings.values()} == {"lamp", "sky", "spot"}
    lamp, azimuth = controls.lights["lamp"].azimuth, controls.camera.angles()[0]
    assert inputs.drag(20, 0, ["left"], alt=True)
    assert controls.lights["lamp"].azimuth == lamp
    assert controls.camera.angles()[0] == pytest.approx(azimuth + math.radians(10))
    assert inputs.drag(20, 0, ["left"]) and controls.lights["lamp"].azimuth != lamp
    assert "Alt+left drag: camera" in inputs.describe()


def test_a_control_on_middle_for_a_light():
    scene = load_scene_text(
        """
objects: [{name: egg, shape: egg}]
lights: [{name: key, orbit: {radius: 3}, control: {button: middle, degrees_per_pixel: 2}}]
"""
    )
    controls = SceneControls.from_scene(scene)
    inputs = InputMap(controls)
    inputs.drag(45, 0, ["middle"])
    assert controls.lights["key"].position() == pytest.approx([0, 0, 3], abs=1e-12)


def test_the_issues_keys_are_all_bound():
    assert [k.shown for k in KEYS] == [
        "R", "Home", "Space", "H", "L", "N", "X", "W", "P", "F", "G", "M", "+", "-", "S",
        "Shift+S", "Ctrl+S", "E", "O", "Esc",
    ]  # fmt: skip
    assert len(set(ACTIONS.values())) + len(set(CTRL_ACTIONS.values())) + len(
        set(SHIFT_ACTIONS.values())) == len(KEYS)
    assert SHIFT_ACTIONS == {"S": "screenshot_hud"} and ACTIONS["S"] == "screenshot"
    assert ACTIONS["EQUAL"] == ACTIONS["PLUS"] == "finer" and CTRL_ACTIONS == {"S": "save"}
    assert {ACTIONS[k] for k in ("W", "P", "F")} == {"line", "point", "fill"}  # renderer's modes


def test_the_app_state_imports_no_pyglet():
    """Bindings, controllers, HUD text and reload run (and are tested) without a window."""
    code = (
        "import sys, eggscene.app.input, eggscene.app.controllers, eggscene.app.hud\n"
        "import eggscene.app.reload\n"
        "assert not [m for m in sys.modules if m.split('.')[0] == 'pyglet'], 'pyglet imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def _screen_x(controls: SceneControls, name: str) -> float:
    """The light's x in normalised device coordinates (right is +)."""
    view = controls.camera.view_matrix()
    p = view[:3, :3] @ controls.lights[name].position() + view[:3, 3]
    return p[0] / -p[2]


def _screen_y(controls: SceneControls, name: str) -> float:
    view = controls.camera.view_matrix()
    p = view[:3, :3] @ controls.lights[name].position() + view[:3, 3]
    return p[1] / -p[2]


# Not near the rim seen from the eye (sin(az) cos(el) = r / distance = 0.5 here), where the
# marker's screen motion turns round and any step of a degree may cross it.
@pytest.mark.parametrize("azimuth", [0, 60, 90, 120, 181, 200, 270, 359])
@pytest.mark.parametrize("elevation", [-45, -10, 0, 40, 100, 175])
@pytest.mark.parametrize("dx", [2, -2])
def test_a_light_follows_the_mouse_in_front_and_behind(azimuth: float, elevation: float, dx: int):
    """Whichever side of the egg the light is on (and over the pole), a small drag right moves
    its marker right on screen, a drag up moves it up, for the whole drag."""
    scene = load_scene(
        SCENES / "two_lights.yaml",
        [f"lights.blue.orbit.azimuth={azimuth}", f"lights.blue.orbit.elevation={elevation}"],
    )
    controls = SceneControls.from_scene(scene)
    inputs = InputMap(controls)
    inputs.press("left")
    x = _screen_x(controls, "blue")
    inputs.drag(dx, 0, ["left"])
    assert (_screen_x(controls, "blue") - x) * dx > 0
    y = _screen_y(controls, "blue")
    inputs.drag(0, dx, ["left"])
    assert (_screen_y(controls, "blue") - y) * dx > 0
    inputs.release("left")


def test_the_sign_is_kept_for_the_whole_drag(two_lights):
    """Dragged right from in front, the light goes on round to the back (its marker then moves
    left, as the orbit turns): the sign is the press's, not re-decided at the rim."""
    controls, inputs = two_lights
    inputs.press("left")
    for _ in range(40):
        inputs.drag(10, 0, ["left"])  # 200 degrees in 5-degree steps: 45 -> 205
    assert angles(controls, "blue")[0] == pytest.approx(math.radians(205))
    inputs.release("left")
    inputs.press("left")  # now behind: a drag right increases the azimuth
    inputs.drag(10, 0, ["left"])
    assert angles(controls, "blue")[0] == pytest.approx(math.radians(210))
