"""The controller that drags a point over its sphere by mouse deltas (a light's or the camera's)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eggscene.geometry.orbit import orbit_position, wrap


@dataclass
class OrbitController:
    """Azimuth and elevation driven by mouse deltas in pixels.

    Mutable on purpose: it is the live state a drag changes; the frozen scene holds the
    file's values and `reset` goes back to them.
    """

    radius: float
    azimuth: float
    elevation: float
    radians_per_pixel: float
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        self._initial = (self.azimuth, self.elevation, self.radius)

    def drag(self, dx: float, dy: float) -> None:
        """Horizontal motion turns the azimuth, vertical motion the elevation, in proportion.

        Elevation wraps like azimuth, so a drag carries the point over the pole.
        """
        self.azimuth = wrap(self.azimuth + dx * self.radians_per_pixel)
        self.elevation = wrap(self.elevation + dy * self.radians_per_pixel)

    def zoom(self, factor: float, lo: float = 0.0, hi: float = math.inf) -> None:
        """Scale the radius by `factor`, kept inside (lo, hi)."""
        self.radius = min(max(self.radius * factor, lo), hi)

    def reset(self) -> None:
        self.azimuth, self.elevation, self.radius = self._initial

    def position(self) -> np.ndarray:
        return orbit_position(self.radius, self.azimuth, self.elevation, self.center)
