"""Point lights: colours, attenuation and where they are (fixed or on an orbit)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.scene.control import Control
from eggscene.scene.options import RGB, Vec3

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Attenuation:
    """att = 1 / (constant + linear d + quadratic d^2), d the light-to-point distance."""

    constant: float = 1.0
    linear: float = 0.0
    quadratic: float = 0.0

    @property
    def is_none(self) -> bool:
        return (self.constant, self.linear, self.quadratic) == (1.0, 0.0, 0.0)

    def factor(self, d: np.ndarray | float) -> np.ndarray | float:
        return 1.0 / (self.constant + self.linear * d + self.quadratic * d * d)


@dataclass(frozen=True)
class Orbit:
    """A point on a sphere: radius > 0, azimuth and elevation in radians, around `center`."""

    radius: float
    azimuth: float = 0.0
    elevation: float = 0.0
    center: Vec3 = (0.0, 0.0, 0.0)

    def position(self) -> np.ndarray:
        from eggscene.geometry.orbit import orbit_position

        return orbit_position(self.radius, self.azimuth, self.elevation, self.center)


@dataclass(frozen=True)
class Light:
    """A point light. Exactly one of `position` (fixed, world space) and `orbit` is set."""

    name: str
    diffuse: RGB = (1.0, 1.0, 1.0)
    specular: RGB = (1.0, 1.0, 1.0)
    ambient: RGB = (0.0, 0.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation)
    enabled: bool = True
    position: Vec3 | None = (0.0, 0.0, 10.0)
    orbit: Orbit | None = None
    control: Control | None = None

    def world_position(self) -> np.ndarray:
        """(3,) float64, world space."""
        import numpy as np

        if self.orbit is not None:
            return self.orbit.position()
        return np.asarray(self.position, dtype=np.float64)
