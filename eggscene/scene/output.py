"""How the formula's values become the picture's (the `output` section): exposure and the
output encoding, and how the file's colours are to be read."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import Choice, Field, Number, Table
from eggscene.scene.options import ENCODINGS

# IEC 61966-2-1's piecewise sRGB transfer function: a line near black, then a 2.4 power.
# Written once here; `shading/glsl/output_encoding.glsl` is tested against it.
SRGB_LINEAR_LIMIT = 0.0031308  # linear values at most this are encoded by the line
SRGB_SLOPE = 12.92
SRGB_DECODE_LIMIT = 0.04045  # the same point, encoded


@dataclass(frozen=True)
class Output:
    """What is done to the formula's colour on its way out, and how the file's colours read."""

    encoding: str = "linear"  # linear: the value is written as it is (the exercise, GL 1.x)
    exposure: float = 0.0  # stops: the colour times 2^exposure, before the clamp
    input_colors: str = "linear"  # srgb: the file's colours are decoded once, at load

    @property
    def scale(self) -> float:
        """2^exposure: what the formula's colour is multiplied by."""
        return 2.0**self.exposure

    def encode(self, value: float) -> float:
        """A linear value in 0..1 as the picture stores it under `encoding`."""
        return srgb_encode(value) if self.encoding == "srgb" else value


def srgb_encode(value: float) -> float:
    """A linear value in 0..1, IEC 61966-2-1 encoded (not a plain power 2.2)."""
    if value <= SRGB_LINEAR_LIMIT:
        return SRGB_SLOPE * value
    return 1.055 * value ** (1 / 2.4) - 0.055


def srgb_decode(value: float) -> float:
    """An sRGB-encoded value in 0..1 as linear light, the inverse of `srgb_encode`; values
    above 1 (a colour may be brighter than white) follow the same curve."""
    if value <= SRGB_DECODE_LIMIT:
        return value / SRGB_SLOPE
    return ((value + 0.055) / 1.055) ** 2.4


EXPOSURE_LIMIT = 24.0  # stops either way: 2^24 keeps a float32 colour's product in range

OUTPUT = Table(
    "output",
    Output,
    (
        Field("encoding", Choice(ENCODINGS), "linear: the formula's clamped value is written "
              "as the display value, as the exercise and OpenGL 1.x do; srgb: it is taken as "
              "linear light and encoded with IEC 61966-2-1's sRGB function"),
        Field("exposure", Number(low=-EXPOSURE_LIMIT, high=EXPOSURE_LIMIT),
              "stops: the formula's colour is multiplied by 2^exposure before the clamp"),
        Field("input_colors", Choice(ENCODINGS), "linear: the file's colours are linear "
              "values; srgb: they are sRGB-encoded (as a paint program's picker gives them) "
              "and decoded once, at load"),
    ),
    doc="How the formula's colour becomes the picture's.",
)
