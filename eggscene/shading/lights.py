"""The lights as the shader sees them: one table, from a scene `Light` to GLSL.

`MEMBERS` lists the fields of GLSL's `struct Light` (rows of `table.Member`), each under the
name of the scene's attribute it comes from (`linear` is `light.attenuation.linear` in Python
and `u_lights[i].linear` in GLSL). Everything else is derived from it: the struct's declaration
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
from collections.abc import Callable, Mapping

import numpy as np

from eggscene.scene import Attenuation, Light
from eggscene.scene.formula import attenuation
from eggscene.shading import table
from eggscene.shading.table import LIGHT_COUNT, Member

UNIFORM = "u_lights"
"""The GLSL array of `Light` structs, one per enabled light: ``uniform Light u_lights[N]``."""

CHUNK = "light_uniforms"
"""The name of the generated chunk that declares the struct and the uniform."""


# fmt: off
POSITION = Member("position", "vec4", None, None,
                  "eye space, set each frame; w = 0: directional, xyz unit, towards it")
"""The light's place in eye space (world space moved by the view), w = 1; for a directional
light (-direction, 0) moved by the view's rotation, as GL_POSITION."""

SPOT_DIRECTION = Member("spot_direction", "vec3", None, "USE_SPOT",
                        "D, the cone's axis, eye space, unit; set each frame")
"""A spot's axis in eye space (moved by the view's rotation); zero for other lights."""

ATTENUATION = tuple(
    Member(f.name, "float", f"attenuation.{f.name}", "USE_ATTENUATION",
           f"att = {attenuation()}" if i == 0 else "")
    for i, f in enumerate(dataclasses.fields(Attenuation))
)
"""One float member per coefficient of `scene.Attenuation`, under its name."""

PER_FRAME = (POSITION, SPOT_DIRECTION)
"""The members the renderer computes each frame (`eye_geometry`), not read off the light."""

MEMBERS = (
    POSITION,
    Member("ambient",   "vec3",  "ambient",               None,              "Ia, as ka * Ia",
           symbol="Ia"),
    Member("diffuse",   "vec3",  "diffuse",               None,              "Id", symbol="Id"),
    Member("specular",  "vec3",  "specular",              "USE_SPECULAR",    "Is", symbol="Is"),
    *ATTENUATION,
    SPOT_DIRECTION,
    Member("cos_cutoff", "float", "spot.cutoff",          "USE_SPOT",        "cos(cutoff)",
           default=math.pi, convert=math.cos),
    Member("exponent",  "float", "spot.exponent",         "USE_SPOT",        "(-L.D)^exponent",
           default=0.0),
)
# fmt: on
"""The struct's fields in declaration order."""


def members(defines: Mapping[str, str]) -> tuple[Member, ...]:
    """The members a program with these #defines (names to values) has."""
    return tuple(m for m in MEMBERS if m.exists(defines))


def uniform_names(count: int, defines: Mapping[str, str]) -> tuple[str, ...]:
    """The uniform of each member of each of `count` lights, as glGetUniformLocation names
    them (``u_lights[1].linear``), light by light."""
    return tuple(uniform_name(i, m) for i in range(count) for m in members(defines))


def uniform_name(index: int, member: Member) -> str:
    return f"{UNIFORM}[{index}].{member.name}"


def uploaded(light: Light, clip: Callable[[object], object]) -> Light:
    """`light` with `clip` applied to every scene value the table uploads (not the members
    set each frame)."""
    return table.uploaded(light, MEMBERS, clip)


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
    width = max(len(f"{m.glsl_type} {m.name};") for m in MEMBERS)

    def field(m: Member) -> str:
        return f"    {f'{m.glsl_type} {m.name};':<{width}}  // {m.comment}".rstrip(" /")

    return "\n".join([
        f"// Generated from eggscene/shading/lights.py (MEMBERS): the {UNIFORM} uniform, one",
        "// Light per enabled light. Edit the table, not this text.",
        "",
        "struct Light {",
        *table.guarded(MEMBERS, field),
        "};",
        "",
        f"uniform Light {UNIFORM}[{LIGHT_COUNT}];",
        "",
    ])  # fmt: skip
