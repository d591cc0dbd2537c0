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
from eggscene.scene import BUTTONS


class Draggable(Protocol):
    def drag(self, dx: float, dy: float) -> None: ...


@dataclass(frozen=True)
class Binding:
    """`button` drags `controller`; `label` names what it moves, for the HUD."""

    button: str
    label: str
    controller: Draggable


@dataclass(frozen=True)
class Key:
    """A key (pyglet's `key` constant name), the app's action name, and what it does."""

    name: str
    action: str
    help: str
    shown: str


# The keys, in the order the HUD lists them.
KEYS = (
    Key("R", "reset", "reset", "R"),
    Key("SPACE", "pause", "pause spin", "Space"),
    Key("H", "hud", "HUD", "H"),
    Key("L", "markers", "markers", "L"),
    Key("N", "normals", "normals", "N"),
    Key("W", "line", "wireframe", "W"),
    Key("P", "point", "points", "P"),
    Key("F", "fill", "filled", "F"),
    Key("S", "screenshot", "screenshot", "S"),
    Key("ESCAPE", "quit", "quit", "Esc"),
)
ACTIONS = {key.name: key.action for key in KEYS}


class InputMap:
    """What each mouse button drags and whether the wheel zooms, for one scene's controls."""

    def __init__(self, controls: SceneControls) -> None:
        scene = controls.scene
        bindings: list[Binding] = []
        for light in scene.lights:
            if light.control is not None and light.name in controls.lights:
                bindings.append(
                    Binding(
                        light.control.button, f"{light.name} light", controls.lights[light.name]
                    )
                )
        if scene.camera.control is not None:
            bindings.append(Binding(scene.camera.control.button, "camera", controls.camera))
        self.bindings = {
            b.button: b for b in sorted(bindings, key=lambda b: BUTTONS.index(b.button))
        }
        self.camera = controls.camera if scene.camera.control is not None else None

    def drag(self, dx: float, dy: float, buttons: Iterable[str]) -> bool:
        """Mouse motion of (dx, dy) pixels (y up) with `buttons` held; True if anything moved."""
        moved = False
        for button in buttons:
            binding = self.bindings.get(button)
            if binding is not None and (dx or dy):
                binding.controller.drag(dx, dy)
                moved = True
        return moved

    def scroll(self, clicks: float) -> bool:
        """The wheel turned `clicks` (> 0 away from the user: towards the target)."""
        if self.camera is None or not clicks:
            return False
        self.camera.zoom(clicks)
        return True

    def describe(self) -> list[str]:
        """One line per binding, for the HUD: 'left drag: blue light'."""
        lines = [f"{b.button} drag: {b.label}" for b in self.bindings.values()]
        if self.camera is not None:
            lines.append("scroll: zoom")
        return lines
