"""Phong coefficients of a surface."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.options import RGB


@dataclass(frozen=True)
class Material:
    """Phong coefficients: ka, kd, ks (RGB, >= 0), the shininess n and an emission ke."""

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
