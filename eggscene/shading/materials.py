"""The material as the shader sees it: one table, from a scene `Material` to GLSL.

`MEMBERS` lists the fields of GLSL's `struct Material` (rows of `table.Member`), each under
its formula's name (`ka` is the scene's `ambient`). Everything else is derived from it: the
generated chunk `material_uniforms` (the uniforms ``u_ka``, their ``u_back_ka`` twins for back
faces with TWO_SIDED, the struct and its accessors `front_material()` and `back_material()`,
included by `material_pars.glsl`), the uniforms a program must have
(`ProgramKey.uniforms`), what the upload policy clips (`uploads`), what the renderer packs,
the colours the range decision looks at (`program.wide_range`) and what the CPU reference
reads (`cpu.formula`). A new material key is a field of `scene/material.py`'s table: its
member follows, under the key's name (a row of `NAMED` gives it another name or a #define);
then the GLSL that uses it and the CPU reference's term. No GL here.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from eggscene.scene import Material
from eggscene.scene.fields import COLOUR
from eggscene.scene.material import MATERIAL
from eggscene.shading import table
from eggscene.shading.table import LIGHT_COUNT, Member

CHUNK = "material_uniforms"
"""The name of the generated chunk that declares the uniforms, the struct and its accessors."""

FRONT, BACK = "u_", "u_back_"
"""The uniforms' prefixes: the node's material, and with TWO_SIDED its back_material."""

TWO_SIDED = "TWO_SIDED"
"""The #define under which the back faces have a material of their own."""

# fmt: off
NAMED = (
    Member("ka",        "vec3",  "ambient",   None,           "ambient reflectance",
           symbol="ka"),
    Member("kd",        "vec3",  "diffuse",   LIGHT_COUNT,    "diffuse reflectance",
           symbol="kd"),
    Member("ks",        "vec3",  "specular",  "USE_SPECULAR", "specular reflectance",
           symbol="ks"),
    Member("shininess", "float", "shininess", "USE_SPECULAR",
           "n >= 0, already limited by the preset (128 for fixed-function)", symbol="n"),
    Member("ke",        "vec3",  "emission",  "USE_EMISSION", "emission", symbol="ke"),
)
# fmt: on
"""The members with a name, a #define or a symbol of their own (the formula calls the scene's
`ambient` ka)."""


def _plain(named: tuple[Member, ...]) -> tuple[Member, ...]:
    """A member for each other field of the scene's material table: under the field's name,
    always declared, a vec3 for a colour and a float for a number."""
    taken = {m.source for m in named}
    return tuple(
        Member(f.name, "vec3" if f.kind is COLOUR else "float", f.name, None, f.doc,
               symbol=f.name)
        for f in MATERIAL.fields
        if f.name is not None and f.name not in taken
    )  # fmt: skip


MEMBERS = NAMED + _plain(NAMED)
"""The struct's fields in declaration order; every vec3 is a colour."""


def members(defines: Mapping[str, str]) -> tuple[Member, ...]:
    """The members a program with these #defines (names to values) has."""
    return tuple(m for m in MEMBERS if m.exists(defines))


def uniform_name(member: Member, back: bool = False) -> str:
    """``u_ka``, or the back face's ``u_back_ka``."""
    return f"{BACK if back else FRONT}{member.name}"


def uniform_names(defines: Mapping[str, str]) -> tuple[str, ...]:
    """The material's uniforms a program with these #defines has: the front's, then with
    TWO_SIDED the back's."""
    sides = (False, True) if TWO_SIDED in defines else (False,)
    return tuple(uniform_name(m, back) for back in sides for m in members(defines))


def uploaded(material: Material, clip: Callable[[object], object]) -> Material:
    """`material` with `clip` applied to every value the table uploads."""
    return table.uploaded(material, MEMBERS, clip)


def colours(material: Material) -> list[tuple[float, ...]]:
    """The material's colours: the value of each vec3 member, RGB."""
    return [m.value(material) for m in MEMBERS if m.glsl_type == "vec3"]


def declaration() -> str:
    """The generated chunk: the uniforms of each side, the struct and its accessors, each
    field under its #define."""
    width = max(len(f"uniform {m.glsl_type} {uniform_name(m)};") for m in MEMBERS)

    def uniform(m: Member) -> str:
        return f"{f'uniform {m.glsl_type} {uniform_name(m)};':<{width}}  // {m.comment}"

    def back(m: Member) -> str:
        return f"uniform {m.glsl_type} {uniform_name(m, back=True)};"

    def accessor(side: str, is_back: bool) -> list[str]:
        return [
            f"Material {side}_material()",
            "{",
            "    Material m;",
            *table.guarded(MEMBERS, lambda m: f"    m.{m.name} = {uniform_name(m, is_back)};"),
            "    return m;",
            "}",
        ]

    return "\n".join([
        "// Generated from eggscene/shading/materials.py (MEMBERS): the material's uniforms,",
        f"// with {TWO_SIDED} their {BACK} twins (the node's back_material, for back faces),",
        "// and struct Material with its accessors. Edit the table, not this text.",
        "",
        *table.guarded(MEMBERS, uniform),
        "",
        f"#if defined({TWO_SIDED})",
        *table.guarded(MEMBERS, back),
        "#endif",
        "",
        "// One side's reflectances, as shade() takes them.",
        "struct Material {",
        *table.guarded(MEMBERS, lambda m: f"    {m.glsl_type} {m.name};"),
        "};",
        "",
        *accessor("front", False),
        "",
        f"#if defined({TWO_SIDED})",
        *accessor("back", True),
        "#endif",
        "",
    ])  # fmt: skip
