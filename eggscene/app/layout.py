"""Where the window's text goes on a lab screen: boxes that stay inside the window and off
each other (the HUD at the top left, the pick's panel at the bottom right, the names at
Fig. 2's tips and Fig. 5's angles wherever their points project), and a window that fits
the screen it opens on. Plain numbers, no pyglet: tested without a window.

Window pixels, y up (pyglet's); a box is (x, y, width, height), (x, y) its bottom left.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from eggscene.app import hud

Box = tuple[float, float, float, float]

SCREEN_SHARE = 0.9  # of the screen's size a window may take: its title bar and a panel too
HUD_SHARE = 1 / 3  # of the window's height the full HUD may cover before it opens compact


def overlaps(a: Box, b: Box) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def inside(box: Box, size: tuple[float, float]) -> bool:
    return box[0] >= 0 and box[1] >= 0 and box[0] + box[2] <= size[0] and box[1] + box[3] <= size[1]


def place_labels(
    labels: Sequence[tuple[str, tuple[float, float], float, float]],
    size: tuple[float, float],
    taken: Sequence[Box] = (),
    margin: float = 0,
) -> list[tuple[str, tuple[float, float]]]:
    """Each (text, (x, y) its top-left corner wanted, width, height) moved into the window
    (inside `margin`) and off the `taken` boxes and the labels placed before it: tried where
    it is, then a line at a time below and above it, nearest first; a label with no room
    left is dropped. (text, (x, y) top-left) of those placed, in their order."""
    width, height = size
    placed: list[Box] = []
    out = []
    for text, (x, y), w, h in labels:
        x = min(max(x, margin), width - margin - w)
        y = min(max(y, margin + h), height - margin)
        tries = [y] + [y + k * s * h for k in range(1, 1 + int(height // max(h, 1)))
                       for s in (-1, 1)]  # fmt: skip
        for top in tries:
            box = (x, top - h, w, h)
            if (x >= margin and top - h >= margin and top <= height - margin
                    and not any(overlaps(box, b) for b in (*taken, *placed))):  # fmt: skip
                placed.append(box)
                out.append((text, (x, top)))
                break
    return out


def fit_lines(lines: Sequence[str], columns: int, rows: int, more: str) -> list[str]:
    """`lines` wrapped to `columns` characters and cut to `rows` lines, the last of them then
    saying `more` (where the rest is): a panel that fits its window."""
    wrapped = [part for line in lines for part in (hud.wrap(line, columns).split("\n") or [""])]
    if len(wrapped) <= rows:
        return wrapped
    return [*wrapped[: max(rows - 1, 0)], more[:columns]] if rows > 0 else []


def hud_mode(width: int, height: int, full_lines: int, line_height: float) -> str:
    """'compact' on a narrow window, or one whose full HUD would cover more than `HUD_SHARE`
    of its height (a wide, low lab screen), else 'full'."""
    if width < hud.SMALL or full_lines * line_height > HUD_SHARE * height:
        return "compact"
    return "full"


def fit_screen(size: tuple[int, int], screen: tuple[int, int] | None) -> tuple[int, int]:
    """The window's size shrunk, keeping its shape, to `SCREEN_SHARE` of the `screen` it opens
    on (None: not known, as it is); never grown."""
    if screen is None or screen[0] <= 0 or screen[1] <= 0:
        return size
    k = min(1.0, SCREEN_SHARE * screen[0] / size[0], SCREEN_SHARE * screen[1] / size[1])
    return (max(1, math.floor(size[0] * k)), max(1, math.floor(size[1] * k)))


def window_point(
    world: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]
) -> tuple[float, float] | None:
    """Where world point `world` (3,) is drawn in a window of `size`: (x, y) pixels,
    bottom-left origin (pyglet's); None behind the eye."""
    clip = projection @ view @ np.append(np.asarray(world, dtype=np.float64), 1.0)
    if clip[3] <= 0:
        return None
    width, height = size
    return (clip[0] / clip[3] + 1) * width / 2, (clip[1] / clip[3] + 1) * height / 2
