"""Positions on a sphere by azimuth and elevation, and the controller that drags them.

The exercise's task 2:  x = R cos(az) cos(el),  y = R sin(el),  z = R sin(az) cos(el).
Angles are radians here; files and the screen use degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TAU = 2 * math.pi


def orbit_position(
    radius: float, azimuth: float, elevation: float, center: tuple[float, float, float] = (0, 0, 0)
) -> np.ndarray:
    """(3,) float64 world-space point on the sphere of `radius` around `center`."""
    ce = math.cos(elevation)
    return np.array(
        [
            center[0] + radius * math.cos(azimuth) * ce,
            center[1] + radius * math.sin(elevation),
            center[2] + radius * math.sin(azimuth) * ce,
        ]
    )


def wrap(angle: float) -> float:
    """`angle` reduced to [0, 2 pi): the sphere is the same, the numbers stay small."""
    return angle % TAU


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
