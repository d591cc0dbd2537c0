"""Point lights: colours, attenuation and where they are (fixed or on an orbit): the `lights`
section."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.scene.control import CONTROL, Control
from eggscene.scene.fields import (
    COLOUR,
    DEGREES,
    VEC3,
    Checks,
    Field,
    Flag,
    Number,
    Section,
    Table,
    Text,
)
from eggscene.scene.options import RGB, Vec3

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Attenuation:
    """att = 1 / (constant + linear d + quadratic d^2), d the light-to-point distance."""

    constant: float = 1.0
    linear: float = 0.0
    quadratic: float = 0.0

    @property
    def is_none(self) -> bool:
        return (self.constant, self.linear, self.quadratic) == (1.0, 0.0, 0.0)

    def factor(self, d: np.ndarray | float) -> np.ndarray | float:
        return 1.0 / (self.constant + self.linear * d + self.quadratic * d * d)


@dataclass(frozen=True)
class Orbit:
    """A point on a sphere: radius > 0, azimuth and elevation in radians, around `center`."""

    radius: float = 10.0
    azimuth: float = 0.0
    elevation: float = 0.0
    center: Vec3 = (0.0, 0.0, 0.0)

    def position(self) -> np.ndarray:
        from eggscene.geometry.orbit import orbit_position

        return orbit_position(self.radius, self.azimuth, self.elevation, self.center)


@dataclass(frozen=True)
class Light:
    """A point light. Exactly one of `position` (fixed, world space) and `orbit` is set."""

    name: str
    diffuse: RGB = (1.0, 1.0, 1.0)
    specular: RGB = (1.0, 1.0, 1.0)
    ambient: RGB = (0.0, 0.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation)
    enabled: bool = True
    position: Vec3 | None = (0.0, 0.0, 10.0)
    orbit: Orbit | None = None
    control: Control | None = None

    def world_position(self) -> np.ndarray:
        """(3,) float64, world space."""
        import numpy as np

        if self.orbit is not None:
            return self.orbit.position()
        return np.asarray(self.position, dtype=np.float64)


def _check_attenuation(c: Checks) -> None:
    """`constant`, `linear` and `quadratic` must not all be 0."""
    if c.values["constant"] == c.values["linear"] == c.values["quadratic"] == 0:
        c.error(None, "constant, linear and quadratic are all 0",
                "the light would be infinitely bright; use constant: 1")  # fmt: skip
        c.values.update(constant=1.0, linear=0.0, quadratic=0.0)


ATTENUATION = Table(
    "attenuation",
    Attenuation,
    (
        Field("constant", Number(low=0.0), "c in att = 1 / (c + l d + q d^2)"),
        Field("linear", Number(low=0.0), "l: fall-off in proportion to the distance d"),
        Field("quadratic", Number(low=0.0), "q: fall-off with the square of the distance"),
    ),
    doc="The diffuse and specular terms (and the ambient one with `lighting.attenuate_ambient`) "
    "are multiplied by att = 1 / (constant + linear d + quadratic d^2), d the distance from the "
    "light to the point. Not all three may be 0.",
    check=_check_attenuation,
)

ORBIT = Table(
    "orbit",
    Orbit,
    (
        Field("radius", Number(low=0.0, low_open=True), "R, the sphere's radius"),
        Field("azimuth", DEGREES, "the angle around the y axis, from +x towards +z"),
        Field("elevation", DEGREES, "the angle above the x-z plane, towards +y"),
        Field("center", VEC3, "the sphere's centre, world space"),
    ),
    doc="A point on a sphere: x = cx + R cos(azimuth) cos(elevation), "
    "y = cy + R sin(elevation), z = cz + R sin(azimuth) cos(elevation). Angles are degrees.",
)


def _check_light(c: Checks) -> None:
    """`color` sets `diffuse` and `specular` together: give it or them, not both. Give
    `position` or `orbit`, not both; only an orbit light takes a `control`. Names are unique
    among the lights."""
    v = c.values
    for key in ("diffuse", "specular"):
        if c.given("color") and c.given(key):
            c.error(key, f"give either color or {key}, not both",
                    "color sets diffuse and specular together")  # fmt: skip
        elif not c.given(key):
            v[key] = v["color"]
    if c.given("position") and c.given("orbit"):
        c.error("orbit", "give either position or orbit, not both",
                "position fixes the light; orbit puts it on a sphere")  # fmt: skip
    if c.given("orbit") or v["orbit"] is not None:
        v["position"] = None
    if v["control"] is not None and v["orbit"] is None:
        c.error("control", "only an orbit light can be controlled",
                "replace position with orbit: {radius, azimuth, elevation}")  # fmt: skip
        v["control"] = None


LIGHT = Table(
    "light",
    Light,
    (
        Field("name", Text(), "unique among the lights; `--set lights.NAME.KEY=...` reaches it"),
        Field("color", COLOUR, "sets diffuse and specular together", attr=None,
              default=(1.0, 1.0, 1.0)),  # fmt: skip
        Field("diffuse", COLOUR, "Id, the diffuse colour (default: color)"),
        Field("specular", COLOUR, "Is, the specular colour (default: color)"),
        Field("ambient", COLOUR, "Ia, added as ka * Ia wherever the light is enabled"),
        Field("attenuation", Section(lambda: ATTENUATION), "fall-off with distance"),
        Field("enabled", Flag(), "false leaves the light out of the formula and the program"),
        Field("position", VEC3, "a fixed place, world space (or give orbit)",
              default=(0.0, 0.0, 10.0)),  # fmt: skip
        Field("orbit", Section(lambda: ORBIT), "a place on a sphere (or give position)"),
        Field("control", Section(lambda: CONTROL), "a mouse button that drags it on its orbit"),
    ),
    doc="Point lights, at most 8 (as OpenGL 1.x). Each is either fixed (`position`) or on a "
    "sphere (`orbit`), which a mouse button can drag (`control`).",
    check=_check_light,
    auto_name=lambda values: "light",
)
