"""Lights: point, directional and spot lights, their colours, attenuation and where they are
(fixed or on an orbit): the `lights` section. As OpenGL 1.x: a directional light is at
infinity (GL position (-direction, 0)), a spot is a point light with a cone."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.scene.control import CONTROL, Control
from eggscene.scene.fields import (
    COLOUR,
    DEGREES,
    VEC3,
    Checks,
    Choice,
    Field,
    Flag,
    Number,
    Section,
    Table,
    Text,
    Vector,
)
from eggscene.scene.formula import attenuation
from eggscene.scene.options import LIGHT_TYPES, RGB, Vec3

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Attenuation:
    """The coefficients of att = 1 / (constant + linear d + quadratic d^2), d the
    light-to-point distance (its text: `scene.formula.attenuation`), which the CPU reference
    (`cpu.formula.attenuation`) and the shader (`lights_pars.glsl`) evaluate. Every field is
    a float: the shader's `struct Light` has one member per field (`shading.lights`), and
    `eggscene explain` prints them all."""

    constant: float = 1.0
    linear: float = 0.0
    quadratic: float = 0.0

    @property
    def is_none(self) -> bool:
        """Whether att is 1 at every distance (the defaults), so a program needs no code."""
        return self == Attenuation()


@dataclass(frozen=True)
class OrbitSpeed:
    """How fast a light moves on its orbit: radians per second of azimuth and elevation."""

    azimuth: float = 0.0
    elevation: float = 0.0


@dataclass(frozen=True)
class Orbit:
    """A point on a sphere: radius > 0, azimuth and elevation in radians, around `center`;
    with a `speed` the angles at time t are `angle + speed * t`."""

    radius: float = 10.0
    azimuth: float = 0.0
    elevation: float = 0.0
    center: Vec3 = (0.0, 0.0, 0.0)
    speed: OrbitSpeed | None = None

    def angles_at(self, time: float = 0.0) -> tuple[float, float]:
        """(azimuth, elevation) in radians at animation time `time` seconds; the speed's
        product reduced exactly before it can overflow (`transform.angle_at`)."""
        if self.speed is None:
            return self.azimuth, self.elevation
        from eggscene.geometry.transform import angle_at

        return (self.azimuth + angle_at(self.speed.azimuth, time),
                self.elevation + angle_at(self.speed.elevation, time))  # fmt: skip

    def position(self, time: float = 0.0) -> np.ndarray:
        """(3,) float64, world space: the point at animation time `time` seconds."""
        from eggscene.geometry.orbit import orbit_position

        return orbit_position(self.radius, *self.angles_at(time), self.center)


@dataclass(frozen=True)
class Spot:
    """A spot light's cone: its axis (`direction`, or towards `target`, or when neither is
    given towards its orbit's centre or the origin), `cutoff` (radians, 0..pi/2, or pi for no
    cone) and `exponent` (0..128): spot = max(-L.D, 0)^exponent inside the cone, 0 outside."""

    direction: Vec3 | None = None
    target: Vec3 | None = None
    cutoff: float = math.pi
    exponent: float = 0.0


@dataclass(frozen=True)
class Light:
    """A light of `type` point, directional or spot.

    A point or spot light is at `position` (fixed, world space) or on its `orbit` (exactly one
    is set). A directional light has `direction` (the way its light travels, world space) or
    an `orbit`, from whose point it shines towards the orbit's centre; it has no position and
    no attenuation. A spot light has its `spot` cone.
    """

    name: str
    diffuse: RGB = (1.0, 1.0, 1.0)
    specular: RGB = (1.0, 1.0, 1.0)
    ambient: RGB = (0.0, 0.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation)
    enabled: bool = True
    position: Vec3 | None = (0.0, 0.0, 10.0)
    orbit: Orbit | None = None
    control: Control | None = None
    type: str = "point"
    direction: Vec3 | None = None
    spot: Spot | None = None

    def world_position(self, time: float = 0.0) -> np.ndarray:
        """(3,) float64, world space: the fixed position or the orbit's point at animation
        time `time` seconds (for a directional light on an orbit, the point it shines
        from)."""
        import numpy as np

        if self.orbit is not None:
            return self.orbit.position(time)
        if self.position is None:
            raise ValueError(f"light {self.name!r}: a directional light given by its direction "
                             "has no position")
        return np.asarray(self.position, dtype=np.float64)

    def travel_direction(
        self, position: np.ndarray | None = None, time: float = 0.0
    ) -> np.ndarray:
        """(3,) unit float64, world space: the way a directional light's light travels, or a
        spot's axis, at animation time `time`. `position` replaces the light's own (an orbit
        being dragged: a spot keeps aiming at its target or its orbit's centre, a directional
        light at its centre)."""
        import numpy as np

        if self.type == "directional" and self.direction is not None:
            return _unit(np.asarray(self.direction, dtype=np.float64))
        if self.type not in ("directional", "spot"):
            raise ValueError(f"light {self.name!r}: a {self.type} light has no direction")
        here = self.world_position(time) if position is None else np.asarray(position, np.float64)
        spot = self.spot or Spot()
        if self.type == "spot" and spot.direction is not None:
            return _unit(np.asarray(spot.direction, dtype=np.float64))
        if self.type == "spot" and spot.target is not None:
            return _unit(np.asarray(spot.target, dtype=np.float64) - here)
        center = self.orbit.center if self.orbit is not None else (0.0, 0.0, 0.0)
        return _unit(np.asarray(center, dtype=np.float64) - here)


def _unit(v: np.ndarray) -> np.ndarray:
    """`v` / |v|, scaled by its largest component first (|v| may pass float64's range); the
    zero vector stays zero."""
    import numpy as np

    largest = float(np.max(np.abs(v)))
    if largest == 0 or not math.isfinite(largest):
        return np.zeros(3) if largest == 0 else np.nan_to_num(np.sign(v))
    scaled = v / largest
    return scaled / float(np.linalg.norm(scaled))


def _check_attenuation(c: Checks) -> None:
    """`constant`, `linear` and `quadratic` must not all be 0."""
    if c.values["constant"] == c.values["linear"] == c.values["quadratic"] == 0:
        c.error(None, "constant, linear and quadratic are all 0",
                "the light would be infinitely bright; use constant: 1")
        c.values.update(constant=1.0, linear=0.0, quadratic=0.0)


_LETTERS = {"constant": "c", "linear": "l", "quadratic": "q"}

ATTENUATION = Table(
    "attenuation",
    Attenuation,
    (
        Field("constant", Number(low=0.0), f"c in att = {attenuation(_LETTERS)}"),
        Field("linear", Number(low=0.0), "l: fall-off in proportion to the distance d"),
        Field("quadratic", Number(low=0.0), "q: fall-off with the square of the distance"),
    ),
    doc="The diffuse and specular terms (and the ambient one with `lighting.attenuate_ambient`) "
    f"are multiplied by att = {attenuation()}, d the distance from the light to the point. "
    "Not all three may be 0.",
    check=_check_attenuation,
)

ORBIT_SPEED = Table(
    "speed",
    OrbitSpeed,
    (
        Field("azimuth", Number(unit="degrees per second"), "how fast the azimuth turns"),
        Field("elevation", Number(unit="degrees per second"), "how fast the elevation turns"),
    ),
    doc="An animation: at time t the light is where azimuth + speed.azimuth * t and "
    "elevation + speed.elevation * t put it (the window's Space pauses it, "
    "`eggscene render --time` picks t).",
)

ORBIT = Table(
    "orbit",
    Orbit,
    (
        Field("radius", Number(low=0.0, low_open=True), "R, the sphere's radius"),
        Field("azimuth", DEGREES, "the angle around the y axis, from +x towards +z"),
        Field("elevation", DEGREES, "the angle above the x-z plane, towards +y"),
        Field("center", VEC3, "the sphere's centre, world space"),
        Field("speed", Section(lambda: ORBIT_SPEED), "moves the light along its orbit with "
              "time"),
    ),
    doc="A point on a sphere: x = cx + R cos(azimuth) cos(elevation), "
    "y = cy + R sin(elevation), z = cz + R sin(azimuth) cos(elevation). Angles are degrees.",
)


def _check_spot(c: Checks) -> None:
    """Give `direction` or `target`, not both."""
    if c.given("direction") and c.given("target"):
        c.error("target", "give either direction or target, not both",
                "direction is the cone's axis; target is a point it aims at")
        c.values["target"] = None


SPOT = Table(
    "spot",
    Spot,
    (
        Field("direction", Vector(3, nonzero=True), "the cone's axis, world space (or target)"),
        Field("target", VEC3, "a point the cone aims at, world space (or direction)"),
        Field("cutoff", Number(low=0.0, high=90.0, also=(180.0,), unit="degrees"),
              "the cone's half-angle; 180: no cone (GL_SPOT_CUTOFF)"),
        Field("exponent", Number(low=0.0, high=128.0),
              "how the light falls off from the axis: max(-L.D, 0)^exponent "
              "(GL_SPOT_EXPONENT)"),
    ),
    doc="A spot light's cone. Its terms are multiplied by spot = max(-L.D, 0)^exponent inside "
    "the cone (where -L.D >= cos(cutoff)) and by 0 outside, L towards the light and D the axis. "
    "With neither direction nor target it aims at its orbit's centre, or the origin.",
    check=_check_spot,
)


def _check_light(c: Checks) -> None:
    """`color` sets `diffuse` and `specular` together: give it or them, not both. Give
    `position` or `orbit`, not both; only an orbit light takes a `control`. A directional
    light has `direction` or an `orbit` (default: direction [0, 0, -1], as OpenGL's light
    at (0, 0, 1, 0)), and neither `position` nor `attenuation`; only a spot light has `spot`,
    and its cone must have an axis (a spot at its own target, or fixed at the origin with
    nothing to aim at, has none). Names are unique among the lights."""
    v = c.values
    for key in ("diffuse", "specular"):
        if c.given("color") and c.given(key):
            c.error(key, f"give either color or {key}, not both",
                    "color sets diffuse and specular together")
        elif not c.given(key):
            v[key] = v["color"]
    kind = v["type"]
    if kind == "directional":
        _check_directional(c)
    else:
        if c.given("direction"):
            c.error("direction", f"a {kind} light takes no direction",
                    "a spot's axis is spot: {direction: [x, y, z]}" if kind == "spot"
                    else "set type: directional, or remove it")
        v["direction"] = None
        if c.given("position") and c.given("orbit"):
            c.error("orbit", "give either position or orbit, not both",
                    "position fixes the light; orbit puts it on a sphere")
    if c.given("orbit") or v["orbit"] is not None:
        v["position"] = None
    if kind == "spot":
        v["spot"] = v["spot"] or Spot()
        _check_aim(c)
    elif c.given("spot"):
        c.error("spot", f"a {kind} light has no spot cone", "set type: spot, or remove it")
        v["spot"] = None
    if v["control"] is not None and v["orbit"] is None:
        c.error("control", "only an orbit light can be controlled",
                "replace position with orbit: {radius, azimuth, elevation}")
        v["control"] = None


def _check_directional(c: Checks) -> None:
    v = c.values
    if c.given("attenuation"):
        c.error("attenuation", "a directional light has no distance, so no attenuation",
                "remove it; or make it a point or spot light")
    v["attenuation"] = Attenuation()
    if c.given("position"):
        c.error("position", "a directional light has no position",
                "give direction: [x, y, z], the way its light travels, or an orbit to shine "
                "from")
    if c.given("direction") and c.given("orbit"):
        c.error("direction", "give either direction or orbit, not both",
                "on an orbit it shines from the orbit's point towards its centre")
        v["direction"] = None
    if v["orbit"] is None and v["direction"] is None:
        v["direction"] = (0.0, 0.0, -1.0)
    v["position"] = None


def _check_aim(c: Checks) -> None:
    """A spot must have an axis: not aimed at its own position."""
    v, spot = c.values, c.values["spot"]
    if spot.direction is not None or v["orbit"] is not None and spot.target is None:
        return  # an orbit's radius is > 0: its centre is never its point
    aim = spot.target if spot.target is not None else (0.0, 0.0, 0.0)
    if v["position"] is not None and tuple(v["position"]) == tuple(aim):
        what = "its target" if spot.target is not None else "the origin, where it aims"
        c.error("spot", f"the spot is at {what}, so its cone has no axis",
                "give spot: {direction: [x, y, z]} or another target")



_DIRECTIONAL = {"properties": {"type": {"const": "directional"}}, "required": ["type"]}
_SPOT = {"properties": {"type": {"const": "spot"}}, "required": ["type"]}
LIGHT_SCHEMA_RULES = (
    ("color or diffuse, not both", {"not": {"required": ["color", "diffuse"]}}),
    ("color or specular, not both", {"not": {"required": ["color", "specular"]}}),
    ("position or orbit, not both", {"not": {"required": ["position", "orbit"]}}),
    ("a control only with an orbit",
     {"if": {"required": ["control"]}, "then": {"required": ["orbit"]}}),
    ("a directional light has no position nor attenuation, and direction or orbit, not both",
     {"if": _DIRECTIONAL, "then": {"properties": {"position": False, "attenuation": False},
                                   "not": {"required": ["direction", "orbit"]}}}),
    ("only a directional light has a direction",
     {"if": {"not": _DIRECTIONAL}, "then": {"properties": {"direction": False}}}),
    ("only a spot light has a spot",
     {"if": {"not": _SPOT}, "then": {"properties": {"spot": False}}}),
)
"""The rules of `_check_light` that JSON Schema can say (`Table.schema_rules`)."""


LIGHT = Table(
    "light",
    Light,
    (
        Field("name", Text(), "unique among the lights; `--set lights.NAME.KEY=...` reaches it"),
        Field("type", Choice(LIGHT_TYPES), "point: at a place; directional: at infinity, "
              "shining one way (GL's w = 0); spot: at a place, in a cone"),
        Field("color", COLOUR, "sets diffuse and specular together", attr=None,
              default=(1.0, 1.0, 1.0)),
        Field("diffuse", COLOUR, "Id, the diffuse colour (default: color)"),
        Field("specular", COLOUR, "Is, the specular colour (default: color)"),
        Field("ambient", COLOUR, "Ia, added as ka * Ia wherever the light is enabled"),
        Field("attenuation", Section(lambda: ATTENUATION), "fall-off with distance"),
        Field("enabled", Flag(), "false leaves the light out of the formula and the program"),
        Field("position", VEC3, "a fixed place, world space (or give orbit)",
              default=(0.0, 0.0, 10.0)),
        Field("direction", Vector(3, nonzero=True), "a directional light's: the way its light "
              "travels, world space (GL position (-direction, 0)); default [0, 0, -1]"),
        Field("orbit", Section(lambda: ORBIT), "a place on a sphere (or give position); a "
              "directional light shines from it towards its centre"),
        Field("spot", Section(lambda: SPOT), "a spot light's cone"),
        Field("control", Section(lambda: CONTROL), "a mouse button that drags it on its orbit"),
    ),
    doc="Lights, at most 8 (as OpenGL 1.x): point, directional or spot. Each is either fixed "
    "(`position`, or a directional light's `direction`) or on a sphere (`orbit`), which a "
    "mouse button can drag (`control`); a spot keeps aiming at its target or its orbit's "
    "centre while it moves, and a directional light's direction follows its orbit point.",
    check=_check_light,
    auto_name=lambda values: "light",
    schema_rules=LIGHT_SCHEMA_RULES,
)
