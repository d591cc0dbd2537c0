"""The lights as the shader sees them: one table, from a scene `Light` to GLSL.

`MEMBERS` lists the fields of GLSL's `struct Light`, each under the name of the scene's
attribute it comes from (`linear` is `light.attenuation.linear` in Python and
`u_lights[i].linear` in GLSL). Everything else is derived from it: the struct's declaration
(the generated chunk `light_uniforms`, included by `lights_pars.glsl`), the uniforms a
program must have (`ProgramKey.uniforms`), what the upload policy clips (`uploads`) and
what the renderer packs. A new light key touches `scene/light.py`, this table, the GLSL
chunk that uses it and the CPU reference. `eye_geometry` gives the members set each frame
(the position, with w = 0 for a directional light, and a spot's axis), for the renderer and
the CPU reference alike. No GL here.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Collection
from dataclasses import dataclass
from itertools import groupby

import numpy as np

from eggscene.scene import Light

UNIFORM = "u_lights"
"""The GLSL array of `Light` structs, one per enabled light: ``uniform Light u_lights[N]``."""

CHUNK = "light_uniforms"
"""The name of the generated chunk that declares the struct and the uniform."""


@dataclass(frozen=True)
class Member:
    """One field of GLSL's `struct Light`.

    Attributes
    ----------
    name : the GLSL field's name: the last part of `source`, prefixed by `convert`'s name
        when the value is converted (`cos_cutoff` is cos(spot.cutoff))
    glsl_type : 'vec4', 'vec3' or 'float'
    source : the attribute path of its value on a scene `Light` (already
        `uploads.as_uploaded`), e.g. 'attenuation.linear'; None for the members set each
        frame (`PER_FRAME`: the position and the spot's axis, moved into eye space)
    define : the #define the field exists under (None: always), so that a program without
        specular neither declares nor expects the light's specular colour
    comment : what it is, for the declaration
    default : the value when `source` passes through None (a point light's `spot`, in a
        program that also draws a spot): the one that changes nothing
    convert : applied to the scene's value before it is uploaded (math.cos for the cutoff)
    """

    name: str
    glsl_type: str
    source: str | None
    define: str | None
    comment: str
    default: object = None
    convert: Callable[[float], float] | None = None

    def scene_value(self, light: Light) -> object:
        """The scene's value (before `convert`), or None when `source` passes through None."""
        if self.source is None:
            raise ValueError(f"{self.name} is set each frame, not read off the scene's light")
        value: object = light
        for part in self.source.split("."):
            if value is None:
                return None
            value = getattr(value, part)
        return value

    def value(self, light: Light) -> object:
        """Its uploaded value for `light`: a (3,) tuple for a vec3, a float for a float."""
        value = self.scene_value(light)
        if value is None:
            value = self.default
        return self.convert(value) if self.convert is not None else value

    def replaced(self, light: Light, value: object) -> Light:
        """`light` with this member's scene value replaced by `value` (for the upload
        policy); `light` itself when it has none (no `spot`)."""
        if self.source is None:
            raise ValueError(f"{self.name} is not a value of the scene's light")
        if self.scene_value(light) is None:
            return light
        return _replaced(light, self.source, value)


def _replaced(obj: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    inner = _replaced(getattr(obj, head), rest, value) if rest else value
    return dataclasses.replace(obj, **{head: inner})


# fmt: off
POSITION = Member("position", "vec4", None, None,
                  "eye space, set each frame; w = 0: directional, xyz unit, towards it")
"""The light's place in eye space (world space moved by the view), w = 1; for a directional
light (-direction, 0) moved by the view's rotation, as GL_POSITION."""

SPOT_DIRECTION = Member("spot_direction", "vec3", None, "USE_SPOT",
                        "D, the cone's axis, eye space, unit; set each frame")
"""A spot's axis in eye space (moved by the view's rotation); zero for other lights."""

PER_FRAME = (POSITION, SPOT_DIRECTION)
"""The members the renderer computes each frame (`eye_geometry`), not read off the light."""

MEMBERS = (
    POSITION,
    Member("ambient",   "vec3",  "ambient",               None,              "Ia, as ka * Ia"),
    Member("diffuse",   "vec3",  "diffuse",               None,              "Id"),
    Member("specular",  "vec3",  "specular",              "USE_SPECULAR",    "Is"),
    Member("constant",  "float", "attenuation.constant",  "USE_ATTENUATION", "att = 1 / (constant"),
    Member("linear",    "float", "attenuation.linear",    "USE_ATTENUATION", "  + linear d"),
    Member("quadratic", "float", "attenuation.quadratic", "USE_ATTENUATION", "  + quadratic d^2)"),
    SPOT_DIRECTION,
    Member("cos_cutoff", "float", "spot.cutoff",          "USE_SPOT",        "cos(cutoff)",
           default=math.pi, convert=math.cos),
    Member("exponent",  "float", "spot.exponent",         "USE_SPOT",        "(-L.D)^exponent",
           default=0.0),
)
# fmt: on
"""The struct's fields in declaration order."""


def members(defines: Collection[str]) -> tuple[Member, ...]:
    """The members a program with these #define names has."""
    return tuple(m for m in MEMBERS if m.define is None or m.define in defines)


def uniform_names(count: int, defines: Collection[str]) -> tuple[str, ...]:
    """The uniform of each member of each of `count` lights, as glGetUniformLocation names
    them (``u_lights[1].linear``), light by light."""
    return tuple(uniform_name(i, m) for i in range(count) for m in members(defines))


def uniform_name(index: int, member: Member) -> str:
    return f"{UNIFORM}[{index}].{member.name}"


def uploaded(light: Light, clip: Callable[[object], object]) -> Light:
    """`light` with `clip` applied to every scene value the table uploads (not the members
    set each frame)."""
    for m in MEMBERS:
        if m.source is not None and m.scene_value(light) is not None:
            light = m.replaced(light, clip(m.scene_value(light)))
    return light


def eye_geometry(
    light: Light, view: np.ndarray, position: object | None = None, time: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The members set each frame: (position (4,), spot axis (3,)), float64, eye space.

    Parameters
    ----------
    light : an enabled light
    view : (4, 4) world -> eye matrix
    position : (3,) world position replacing the light's own (an orbit being dragged); a
        spot then keeps aiming at its target or its orbit's centre and a directional orbit
        light shines from it towards its centre (`Light.travel_direction`)
    time : animation time in seconds (an orbit with a speed moves)

    Returns
    -------
    position : (x, y, z, 1), the light's place in eye space; for a directional light
        (-direction, 0), the unit vector towards it moved by the view's rotation only, as
        OpenGL moves a GL_POSITION with w = 0
    spot_direction : a spot's unit axis moved by the view's rotation; zero for other lights
    """
    rotation = view[:3, :3]
    here = None if position is None else np.asarray(position, dtype=np.float64)
    axis = np.zeros(3)
    if light.type == "directional":
        towards = _unit(rotation @ -light.travel_direction(here, time))
        return np.append(towards, 0.0), axis
    world = light.world_position(time) if here is None else here
    if light.type == "spot":
        axis = _unit(rotation @ light.travel_direction(here, time))
    return np.append(world @ rotation.T + view[:3, 3], 1.0), axis


def _unit(v: np.ndarray) -> np.ndarray:
    length = float(np.linalg.norm(v))
    return v / length if length > 0 else v


def declaration() -> str:
    """The generated chunk: the struct, each field under its #define, and the uniform."""
    lines = [
        f"// Generated from eggscene/shading/lights.py (MEMBERS): the {UNIFORM} uniform, one",
        "// Light per enabled light. Edit the table, not this text.",
        "",
        "struct Light {",
    ]
    width = max(len(f"{m.glsl_type} {m.name};") for m in MEMBERS)
    for define, group in groupby(MEMBERS, key=lambda m: m.define):
        if define is not None:
            lines.append(f"#if defined({define})")
        for m in group:
            field = f"{m.glsl_type} {m.name};"
            lines.append(f"    {field:<{width}}  // {m.comment}".rstrip(" /"))
        if define is not None:
            lines.append("#endif")
    lines += ["};", "", f"uniform Light {UNIFORM}[NUM_POINT_LIGHTS];", ""]
    return "\n".join(lines)
