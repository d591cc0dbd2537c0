"""The controller that drags a point over its sphere by mouse deltas (a light's or the camera's)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eggscene.geometry.orbit import orbit_position, wrap
from eggscene.geometry.transform import angle_at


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
    # +1 or -1 per axis: which way a pixel right (up) turns the azimuth (elevation); set by
    # `orient` when a drag starts, so that the point follows the mouse.
    signs: tuple[float, float] = (1.0, 1.0)
    # radians per second of azimuth and elevation (a moving light's `orbit.speed`): at time t
    # the point is at the live angles plus speed * t, so that a drag shifts the moving point
    speeds: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        self._initial = (self.azimuth, self.elevation, self.radius)

    def drag(self, dx: float, dy: float) -> None:
        """Horizontal motion turns the azimuth, vertical motion the elevation, in proportion
        (times `signs`).

        Elevation wraps like azimuth, so a drag carries the point over the pole.
        """
        sx, sy = self.signs
        self.azimuth = wrap(self.azimuth + sx * dx * self.radians_per_pixel)
        self.elevation = wrap(self.elevation + sy * dy * self.radians_per_pixel)

    def orient(self, view: np.ndarray) -> None:
        """Choose `signs` so that the point, seen through `view` ((4, 4) world -> eye space,
        a perspective camera looking down -z), moves on screen the way the mouse does: right
        for a drag right, up for a drag up, whether it is in front of its centre or behind.

        Called when a drag starts and kept for the whole drag: re-deciding mid-drag would
        stop the point at the rim, where its screen motion turns round. Where the screen
        motion is zero (exactly at the rim) the sign stays as it was.
        """
        p = view[:3, :3] @ self.position() + view[:3, 3]  # eye space
        a, e = self.azimuth, self.elevation
        # d(position)/d(angle) / radius, world space
        d_azimuth = np.array([-math.sin(a) * math.cos(e), 0.0, math.cos(a) * math.cos(e)])
        d_elevation = np.array(
            [-math.cos(a) * math.sin(e), math.cos(e), -math.sin(a) * math.sin(e)]
        )
        signs = list(self.signs)
        for axis, tangent in ((0, d_azimuth), (1, d_elevation)):
            t = view[:3, :3] @ tangent  # eye space, per radian over the radius
            if p[2] < 0:  # in front of the eye: d(x / -z) has the sign of x t_z - t_x z
                speed = p[axis] * t[2] - t[axis] * p[2]
                scale = abs(p[axis] * t[2]) + abs(t[axis] * p[2])
            else:  # behind the eye (not projected): its direction in the eye's plane
                speed, scale = t[axis], 1.0
            if abs(speed) > 1e-9 * scale:
                signs[axis] = math.copysign(1.0, speed)
        self.signs = (signs[0], signs[1])

    def zoom(self, factor: float, lo: float = 0.0, hi: float = math.inf) -> None:
        """Scale the radius by `factor`, kept inside (lo, hi)."""
        self.radius = min(max(self.radius * factor, lo), hi)

    def reset(self) -> None:
        self.azimuth, self.elevation, self.radius = self._initial

    def position(self, time: float = 0.0) -> np.ndarray:
        """(3,) float64, world space: the point at animation time `time` seconds."""
        azimuth, elevation = self.azimuth, self.elevation
        if self.speeds != (0.0, 0.0):  # as `Orbit.angles_at`, so that render and window agree
            azimuth += angle_at(self.speeds[0], time)
            elevation += angle_at(self.speeds[1], time)
        return orbit_position(self.radius, azimuth, elevation, self.center)
