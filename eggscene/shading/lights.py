"""The point lights as the shader sees them: one table, from a scene `Light` to GLSL.

`MEMBERS` lists the fields of GLSL's `struct Light`, each under the name of the scene's
attribute it comes from (`linear` is `light.attenuation.linear` in Python and
`u_lights[i].linear` in GLSL). Everything else is derived from it: the struct's declaration
(the generated chunk `light_uniforms`, included by `lights_pars.glsl`), the uniforms a
program must have (`ProgramKey.uniforms`), what the upload policy clips (`uploads`) and
what the renderer packs. A new light key touches `scene/light.py`, this table, the GLSL
chunk that uses it and the CPU reference. No GL here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Collection
from dataclasses import dataclass
from functools import reduce
from itertools import groupby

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
    name : the GLSL field's name, and the last part of `source`
    glsl_type : 'vec3' or 'float'
    source : the attribute path of its value on a scene `Light` (already
        `uploads.as_uploaded`), e.g. 'attenuation.linear'; None for the position, which the
        renderer moves into eye space each frame
    define : the #define the field exists under (None: always), so that a program without
        specular neither declares nor expects the light's specular colour
    comment : what it is, for the declaration
    """

    name: str
    glsl_type: str
    source: str | None
    define: str | None
    comment: str

    def value(self, light: Light) -> object:
        """Its value for `light`: a (3,) tuple for a vec3, a float for a float."""
        if self.source is None:
            raise ValueError(f"{self.name} is set each frame, not read off the scene's light")
        return reduce(getattr, self.source.split("."), light)

    def replaced(self, light: Light, value: object) -> Light:
        """`light` with this member's value replaced by `value` (for the upload policy)."""
        if self.source is None:
            raise ValueError(f"{self.name} is not a value of the scene's light")
        return _replaced(light, self.source, value)


def _replaced(obj: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    inner = _replaced(getattr(obj, head), rest, value) if rest else value
    return dataclasses.replace(obj, **{head: inner})


# fmt: off
POSITION = Member("position", "vec3", None, None, "eye space, set each frame")
"""The one member the renderer computes each frame (world space moved by the view)."""

MEMBERS = (
    POSITION,
    Member("ambient",   "vec3",  "ambient",               None,              "Ia, as ka * Ia"),
    Member("diffuse",   "vec3",  "diffuse",               None,              "Id"),
    Member("specular",  "vec3",  "specular",              "USE_SPECULAR",    "Is"),
    Member("constant",  "float", "attenuation.constant",  "USE_ATTENUATION", "att = 1 / (constant"),
    Member("linear",    "float", "attenuation.linear",    "USE_ATTENUATION", "  + linear d"),
    Member("quadratic", "float", "attenuation.quadratic", "USE_ATTENUATION", "  + quadratic d^2)"),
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
    """`light` with `clip` applied to every value the table uploads (not the position)."""
    for m in MEMBERS:
        if m.source is not None:
            light = m.replaced(light, clip(m.value(light)))
    return light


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
