"""Phong coefficients of a surface (the `materials` section, and an object's `material`)."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import COLOUR, Field, Number, Table
from eggscene.scene.options import RGB


@dataclass(frozen=True)
class Material:
    """Phong coefficients: ka, kd, ks (RGB, >= 0), the shininess n and an emission ke.
    The defaults are OpenGL's."""

    ambient: RGB = (0.2, 0.2, 0.2)
    diffuse: RGB = (0.8, 0.8, 0.8)
    specular: RGB = (0.0, 0.0, 0.0)
    shininess: float = 0.0
    emission: RGB = (0.0, 0.0, 0.0)
    name: str | None = None

    @property
    def has_specular(self) -> bool:
        return any(c > 0 for c in self.specular)

    @property
    def has_emission(self) -> bool:
        return any(c > 0 for c in self.emission)


MATERIAL = Table(
    "material",
    Material,
    (
        Field("ambient", COLOUR, "ka: reflects the lights' ambient colour and the global ambient"),
        Field("diffuse", COLOUR, "kd: reflects max(N.L, 0) of each light's diffuse colour"),
        Field("specular", COLOUR, "ks: reflects the highlight, (R.V)^n of each light's specular"),
        Field("shininess", Number(low=0.0), "n, the highlight's exponent (sharper when larger)"),
        Field("emission", COLOUR, "ke: light the surface gives off itself, added unlit"),
    ),
    doc="Colours are RGB, each component finite and >= 0 (usually 0..1); the defaults are "
    "OpenGL's.",
)
