"""Positions on a sphere by azimuth and elevation.

The exercise's task 2:  x = R cos(az) cos(el),  y = R sin(el),  z = R sin(az) cos(el).
Angles are radians here; files and the screen use degrees.
"""

from __future__ import annotations

import math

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
