"""How the lighting formula is evaluated (the `lighting` section)."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.material import Material
from eggscene.scene.options import RGB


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

    def shininess(self, material: Material) -> float:
        if self.shininess_limit is None:
            return material.shininess
        return min(material.shininess, self.shininess_limit)
