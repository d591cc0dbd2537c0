"""The window: its size, background and multisampling."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import UNIT_COLOUR, Field, Number, Table, Vector
from eggscene.scene.options import RGB, SAMPLES, WINDOW_SIZES


@dataclass(frozen=True)
class Window:
    size: tuple[int, int] = (800, 800)
    background: RGB = (0.0, 0.0, 0.0)
    samples: int = 0  # multisampling; 0 draws each pixel from its centre alone, exactly


WINDOW = Table(
    "window",
    Window,
    (
        Field(
            "size",
            Vector(2, Number(low=WINDOW_SIZES[0], high=WINDOW_SIZES[1], integer=True),
                   names="[w, h]"),
            "[width, height] in pixels, of the window and of `eggscene render`'s picture",
        ),
        Field("background", UNIT_COLOUR, "the clear colour, RGB in 0..1"),
        Field(
            "samples",
            Number(low=min(SAMPLES), high=max(SAMPLES), integer=True, only=SAMPLES),
            "multisampling (anti-aliased edges), of the window and of `eggscene render`'s "
            "picture; 0: off, every pixel exactly its centre's colour; at most the driver's "
            "GL_MAX_SAMPLES (4 on llvmpipe)",
        ),
    ),
    doc="The window `eggscene run` opens, and the picture `eggscene render` draws.",
)
