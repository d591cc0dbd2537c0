"""How the lighting formula is evaluated (the `lighting` section)."""

from __future__ import annotations

import dataclasses
import os
import re
from dataclasses import dataclass
from pathlib import Path

from eggscene.files import Unreadable, read_regular
from eggscene.scene.fields import COLOUR, Checks, Choice, Field, Flag, Table, Text
from eggscene.scene.material import Material
from eggscene.scene.options import MODELS, PRESETS, RGB, SHADINGS, VIEWERS


@dataclass(frozen=True)
class Lighting:
    """How the formula is evaluated; `shininess_limit` is 128 under the fixed-function preset."""

    model: str = "phong"  # phong: (R.V)^n; blinn: (N.H)^n
    shading: str = "phong"  # phong: per fragment; gouraud: per vertex; flat: once per triangle
    viewer: str = "local"  # local: V towards the eye; infinite: V = view axis
    global_ambient: RGB = (0.0, 0.0, 0.0)
    attenuate_ambient: bool = False
    preset: str | None = None
    shininess_limit: float | None = None
    two_sided: bool = False  # GL_LIGHT_MODEL_TWO_SIDE
    function: str | None = None  # the student's light_term file, absolute; None: built in
    function_source: str = ""  # its text, read when the scene loads

    def files(self) -> tuple[str, ...]:
        """The files this section reads (the student's function), for live reload."""
        return (self.function,) if self.function else ()

    def shininess(self, material: Material) -> float:
        if self.shininess_limit is None:
            return material.shininess
        return min(material.shininess, self.shininess_limit)

    def limited(self, material: Material) -> Material:
        """`material` as the formula takes it: its shininess at most `shininess_limit`."""
        shininess = self.shininess(material)
        if shininess == material.shininess:
            return material
        return dataclasses.replace(material, shininess=shininess)


# OpenGL 1.x's fixed-function lighting, as far as the formula goes; keys given beside the
# preset override it.
FIXED_FUNCTION = {
    "model": "blinn",
    "shading": "gouraud",
    "viewer": "infinite",
    "global_ambient": (0.2, 0.2, 0.2),
    "attenuate_ambient": True,
    "shininess_limit": 128.0,
}


FUNCTION_BYTES = 64_000
"""A student's light_term file's limit: a page of GLSL is 2 KB; past 64 KB it is not one."""

SIGNATURE = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)"
"""What the student's file defines (any parameter names)."""

_SIGNATURE = re.compile(r"\bvec3\s+light_term\s*\(\s*Light\s+\w+\s*,\s*Material\s+\w+\s*,"
                        r"\s*vec3\s+\w+\s*,\s*vec3\s+\w+\s*,\s*vec3\s+\w+\s*\)")
_FORBIDDEN = re.compile(r"^\s*(uniform|#\s*version|#\s*include)\b", re.MULTILINE)


def function_problem(name: str, text: str) -> str | None:
    """Why `text` (the file `name`) cannot be the student's function, located
    (`name:LINE: ...`): a uniform, #version or #include, or no light_term of the signature;
    None when it may be (only the compiler can say it is). Needs no GL, so `check` says it."""
    forbidden = _FORBIDDEN.search(text)
    if forbidden is not None:
        line = text.count("\n", 0, forbidden.start()) + 1
        directive = re.sub(r"#\s+", "#", forbidden.group(1))  # `#  include` named `#include`
        return f"{name}:{line}: {directive} is not allowed: the file holds light_term only"
    if _SIGNATURE.search(text) is None:
        return f"{name}:1: no function {SIGNATURE}"
    return None


def _check(c: Checks) -> None:
    """`preset: fixed-function` sets `model: blinn`, `shading: gouraud`, `viewer: infinite`,
    `global_ambient: [0.2, 0.2, 0.2]`, `attenuate_ambient: true` and limits the shininess to
    128, as OpenGL 1.x; each of those keys given beside the preset wins over it."""
    if c.values["preset"] == "fixed-function":
        for key, value in FIXED_FUNCTION.items():
            if not c.given(key):
                c.values[key] = value
    written = c.values.get("function")
    if written:
        _read_function(c, Path(os.path.abspath(c.directory / written)))


def _read_function(c: Checks, path: Path) -> None:
    """Read the student's file now (bounded, a regular file only), so that `check` reports a
    missing or unreadable file at `function`; the text is compiled with the program."""
    c.values["function"] = str(path)
    try:
        raw = read_regular(path, FUNCTION_BYTES, "GLSL", "one function fits in a few KB")
    except Unreadable as error:
        c.error("function", error.message,
                error.hint or "the path is relative to the scene file's folder")
        return
    try:
        c.values["function_source"] = text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        c.error("function", f"not UTF-8 text (byte {error.start})", "save it as UTF-8")
        return
    problem = function_problem(path.name, text)
    if problem is not None:
        c.error("function", problem, "`eggscene grade --template` prints a starter file")


LIGHTING = Table(
    "lighting",
    Lighting,
    (
        Field("model", Choice(MODELS),
              "specular: phong (R.V)^n, the exercise's formula, or blinn (N.H)^n"),
        Field("shading", Choice(SHADINGS), "phong: per fragment; gouraud: per vertex, "
              "interpolated (GL_SMOOTH); flat: once per triangle, at its centroid"),
        Field("viewer", Choice(VIEWERS),
              "local: V from the point to the eye; infinite: V is the view axis"),
        Field("global_ambient", COLOUR, "Ga, added as ka * Ga"),
        Field("attenuate_ambient", Flag(), "whether each light's ambient term is attenuated too"),
        Field("two_sided", Flag(), "back faces (wound clockwise on screen) are lit with the "
              "flipped normal -N and the object's back_material (GL_LIGHT_MODEL_TWO_SIDE)"),
        Field("preset", Choice(PRESETS), "fixed-function: OpenGL 1.x semantics (blinn, gouraud, "
              "infinite viewer, global ambient 0.2, ambient attenuated, shininess at most 128); "
              "keys given beside it override it"),
        Field("function", Text(), "FILE.glsl, relative to the scene file's folder: the "
              "student's `vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)` in "
              "place of the built-in per-light term, in every shading (GLSL 3.30, no #version, "
              "no uniforms; every Light and Material member exists, zero where the scene has "
              "none; `eggscene grade --template` prints a starter file)", default=None,
              example="my_light.glsl"),
    ),
    doc="How the formula is evaluated.",
    check=_check,
)
