"""How the lighting formula is evaluated (the `lighting` section)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from eggscene.scene.fields import COLOUR, Checks, Choice, Field, Flag, Table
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


def _check(c: Checks) -> None:
    """`preset: fixed-function` sets `model: blinn`, `shading: gouraud`, `viewer: infinite`,
    `global_ambient: [0.2, 0.2, 0.2]`, `attenuate_ambient: true` and limits the shininess to
    128, as OpenGL 1.x; each of those keys given beside the preset wins over it."""
    if c.values["preset"] == "fixed-function":
        for key, value in FIXED_FUNCTION.items():
            if not c.given(key):
                c.values[key] = value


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
    ),
    doc="How the formula is evaluated.",
    check=_check,
)
