"""The window's `--compare`: two sides of one scene on one camera and one set of lights.

Plain objects, no GL: where each side is drawn (split: two viewports side by side; wipe: both
over the whole window, the right shown beyond a divider the mouse moves), which side a window
point is on, the HUD's line naming what differs and the picked point's panel in two columns.
The window draws, and translates its events into these calls.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, replace

from eggscene.app.controllers import SceneControls, live_scene
from eggscene.scene import Scene

TOGGLE_KEY = "C"  # pyglet's key name: split <-> wipe
MODES = ("split", "wipe")


@dataclass(frozen=True)
class Viewport:
    """Where one side is drawn, in framebuffer pixels, bottom-left origin (GL's).

    Attributes
    ----------
    side : 'left' (the scene) or 'right' (with the overrides)
    x, y, width, height : the viewport the side is drawn in (its picture's size)
    shown : (x, y, width, height), the part of the window the side may cover (the scissor)
    """

    side: str
    x: int
    y: int
    width: int
    height: int
    shown: tuple[int, int, int, int]


class CompareView:
    """The comparison's layout: `mode` ('split' or 'wipe') and the wipe's `divider` (0..1
    of the window's width)."""

    def __init__(self, overrides: Sequence[str], mode: str = "split") -> None:
        if mode not in MODES:
            raise ValueError(f"mode {mode!r}: one of {', '.join(MODES)}")
        self.overrides = tuple(overrides)
        self.mode = mode
        self.divider = 0.5

    def toggle(self) -> None:
        self.mode = MODES[(MODES.index(self.mode) + 1) % len(MODES)]

    def move_divider(self, x: float, width: int) -> None:
        """The wipe's divider at window x (any unit, with `width` in the same)."""
        self.divider = min(max(x / max(width, 1), 0.0), 1.0)

    def viewports(self, width: int, height: int) -> tuple[Viewport, Viewport]:
        """(left, right) for a framebuffer of `width` x `height`: split gives each its half
        (the left the extra pixel of an odd width); wipe gives each the whole window, the
        left shown up to the divider and the right beyond it."""
        if self.mode == "split":
            half = (width + 1) // 2
            return (Viewport("left", 0, 0, half, height, (0, 0, half, height)),
                    Viewport("right", half, 0, width - half, height,
                             (half, 0, width - half, height)))  # fmt: skip
        cut = round(self.divider * width)
        return (Viewport("left", 0, 0, width, height, (0, 0, cut, height)),
                Viewport("right", 0, 0, width, height, (cut, 0, width - cut, height)))

    def at(self, x: int, y: int, width: int, height: int) -> tuple[Viewport, tuple[int, int]]:
        """The side shown at framebuffer point (x, y) (bottom-left origin) and the point in
        that side's picture, top-left origin (as `explain --pixel`)."""
        for port in self.viewports(width, height):
            sx, sy, sw, sh = port.shown
            if sx <= x < sx + sw and sy <= y < sy + sh:
                return port, (x - port.x, port.height - 1 - (y - port.y))
        port = self.viewports(width, height)[0]  # on no side (a zero-width one): the left
        return port, (min(x, port.width - 1), port.height - 1 - y)

    def hud_line(self) -> str:
        """The HUD's line naming what the right side changes, and the key."""
        where = "right" if self.mode == "split" else f"right of the divider ({TOGGLE_KEY}: split)"
        other = "wipe" if self.mode == "split" else "split"
        return f"{where}: {', '.join(self.overrides)}  ({TOGGLE_KEY}: {other})"


def right_live(controls: SceneControls, right: Scene) -> Scene:
    """`right` with the window's live lights and camera (those of `controls`, which drive
    both sides): what the right side draws, for the CPU reference."""
    return live_scene(replace(controls, scene=right))


def two_columns(left: Sequence[str], right: Sequence[str], heads: tuple[str, str],
                columns: int = 160, gap: int = 3) -> list[str]:  # fmt: skip
    """Two panels' lines side by side under their `heads`, each wrapped to its half of
    `columns` characters (the left padded to its widest line)."""
    half = max((columns - gap) // 2, 8)

    def wrapped(lines: Sequence[str]) -> list[str]:
        return [part for line in lines for part in (textwrap.wrap(
            line, half, subsequent_indent="  ", drop_whitespace=False) or [""])]

    left, right = wrapped([heads[0], *left]), wrapped([heads[1], *right])
    width = max(len(line) for line in left)
    rows = max(len(left), len(right))
    return [((left[i] if i < len(left) else "").ljust(width + gap)
             + (right[i] if i < len(right) else "")).rstrip() for i in range(rows)]
