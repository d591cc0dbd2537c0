"""The window: its size and background."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import UNIT_COLOUR, Field, Number, Table, Vector
from eggscene.scene.options import RGB, WINDOW_SIZES


@dataclass(frozen=True)
class Window:
    size: tuple[int, int] = (800, 800)
    background: RGB = (0.0, 0.0, 0.0)


WINDOW = Table(
    "window",
    Window,
    (
        Field(
            "size",
            Vector(2, Number(low=WINDOW_SIZES[0], high=WINDOW_SIZES[1], integer=True)),
            "[width, height] in pixels, of the window and of `eggscene render`'s picture",
        ),
        Field("background", UNIT_COLOUR, "the clear colour, RGB in 0..1"),
    ),
    doc="The window `eggscene run` opens, and the picture `eggscene render` draws.",
)
