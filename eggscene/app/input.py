"""Mouse buttons -> controllers, and the keys, as the scene binds them. No pyglet here.

The window translates its events into these calls (button names 'left', 'middle', 'right';
deltas in pixels with y up, as pyglet reports them), so the bindings are tested by feeding
synthetic events, without a window.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

from eggscene.app.controllers import SceneControls
from eggscene.app.orbit import OrbitController
from eggscene.scene import BUTTONS


class Draggable(Protocol):
    def drag(self, dx: float, dy: float) -> None: ...


@dataclass(frozen=True)
class Binding:
    """`button` drags `controller`; `label` names what it moves, for the HUD."""

    button: str
    label: str
    controller: Draggable
    light: str | None = None  # the light's name, for a light's binding


@dataclass(frozen=True)
class Key:
    """A key (pyglet's `key` constant name), the app's action name, and what it does;
    `ctrl` / `shift`: with Ctrl / Shift held; `also`: other keys (pyglet names) that do the
    same."""

    name: str
    action: str
    help: str
    shown: str
    ctrl: bool = False
    also: tuple[str, ...] = ()
    shift: bool = False


# The window's keys, in the order the HUD lists them.
KEYS = (
    Key("R", "reset", "reset", "R"),
    Key("HOME", "home", "camera to file's view", "Home"),
    Key("SPACE", "pause", "pause spin", "Space"),
    Key("H", "hud", "HUD full/compact/off", "H"),
    Key("L", "markers", "markers", "L"),
    Key("N", "normals", "normals", "N"),
    Key("X", "no_normals", "no normals (Fig. 3)", "X"),
    Key("W", "line", "wireframe", "W"),
    Key("P", "point", "points", "P"),
    Key("F", "fill", "filled", "F"),
    Key("G", "shading", "shading", "G"),
    Key("M", "model", "phong/blinn", "M"),
    Key("PLUS", "finer", "resolution x2", "+", also=("EQUAL", "NUM_ADD")),
    Key("MINUS", "coarser", "resolution /2", "-", also=("NUM_SUBTRACT",)),
    Key("S", "screenshot", "screenshot", "S"),
    Key("S", "screenshot_hud", "screenshot with HUD", "Shift+S", shift=True),
    Key("S", "save", "save orbits to file", "Ctrl+S", ctrl=True),
    Key("E", "pick", "/Ctrl+click: explain", "E"),
    Key("O", "orbits", "orbit angles", "O"),
    Key("ESCAPE", "quit", "quit (unpicks first)", "Esc"),
)
ACTIONS = {name: k.action for k in KEYS if not (k.ctrl or k.shift)
           for name in (k.name, *k.also)}  # fmt: skip
CTRL_ACTIONS = {name: k.action for k in KEYS if k.ctrl for name in (k.name, *k.also)}
SHIFT_ACTIONS = {name: k.action for k in KEYS if k.shift for name in (k.name, *k.also)}
NO_LIGHT_BINDING = "no light has a mouse binding: give an orbit light control: {button: left}"


class InputMap:
    """What each mouse button drags and whether the wheel zooms, for one scene's controls."""

    def __init__(self, controls: SceneControls) -> None:
        scene = controls.scene
        bindings: list[Binding] = []
        for light in scene.lights:
            if light.control is not None and light.name in controls.lights:
                bindings.append(
                    Binding(
                        light.control.button,
                        f"{light.name} light",
                        controls.lights[light.name],
                        light.name,
                    )  # fmt: skip
                )
        self.alt_camera = False  # Alt+left drags the camera (its own button being taken)
        camera_button = scene.camera.control.button if scene.camera.control else None
        if camera_button is None:
            # A scene that binds no camera still gets one to orbit and zoom: on the middle
            # button, or, when a light has that, on Alt+left (a laptop's touchpad has no middle).
            taken = {b.button for b in bindings}
            camera_button = "middle" if "middle" not in taken else None
            self.alt_camera = camera_button is None
        if camera_button is not None:
            bindings.append(Binding(camera_button, "camera", controls.camera))
        self.bindings = {
            b.button: b for b in sorted(bindings, key=lambda b: BUTTONS.index(b.button))
        }
        self.camera = controls.camera
        self.camera_button = camera_button
        self.view = controls.camera  # the camera a light's drag is oriented by
        self.light_bindings = {b.light: b for b in self.bindings.values() if b.light}
        self._held: set[str] = set()

    def press(self, button: str) -> None:
        """`button` went down: a light it drags is oriented for this drag (`orient`), so that
        it follows the mouse on screen wherever it is on its sphere."""
        binding = self.bindings.get(button)
        if binding is not None and isinstance(binding.controller, OrbitController):
            binding.controller.orient(self.view.view_matrix())
        self._held.add(button)

    def release(self, button: str) -> None:
        self._held.discard(button)

    def drag(
        self, dx: float, dy: float, buttons: Iterable[str], pan: bool = False, height: float = 1,
        alt: bool = False,
    ) -> bool:
        """Mouse motion of (dx, dy) pixels (y up) with `buttons` held; True if anything moved.

        `pan` (Shift held): the camera's button pans the camera instead, in a view `height`
        pixels high. `alt` (Alt held): the left button drags the camera when it has no button
        of its own (`alt_camera`). A button that moves without a `press` (a test's synthetic
        event) is pressed first."""
        moved = False
        for button in buttons:
            binding = self.bindings.get(button)
            if alt and self.alt_camera and button == "left":
                binding = Binding("left", "camera", self.camera)
            if binding is None or not (dx or dy):
                continue
            if button not in self._held:
                self.press(button)
            if pan and binding.controller is self.camera:
                self.camera.pan(dx, dy, height)
            else:
                binding.controller.drag(dx, dy)
            moved = True
        return moved

    def scroll(self, clicks: float) -> bool:
        """The wheel turned `clicks` (> 0 away from the user: towards the target)."""
        if not clicks:
            return False
        self.camera.zoom(clicks)
        return True

    def dragging(self) -> list[str]:
        """The names of the lights being dragged (buttons held), for the compact HUD."""
        return [name for name, b in self.light_bindings.items() if b.button in self._held]

    def describe(self) -> list[str]:
        """What the buttons do, for the HUD: 'left drag: blue light', ...; for a scene with no
        light bound, that none is and how to bind one."""
        lines = [f"{b.button} drag: {b.label}" for b in self.bindings.values()]
        if self.alt_camera:
            lines.append("Alt+left drag: camera")
        lines.append(f"Shift+{self.camera_button or 'Alt+left'} drag: pan")
        lines.append("scroll: zoom")
        if not self.light_bindings:
            lines.append(NO_LIGHT_BINDING)
        return lines
