"""4x4 matrices for the scene graph and the camera (column vectors, OpenGL conventions).

Pure numpy: the renderer, the CPU reference and the tools share them.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

# 1 / tan(fov_y / 2) at most: a field of view of 1e-320 degrees would give inf (and NaN in
# the shader); at this it is the view of a point, finite in float32.
MAX_FOCAL = 1e30


def translate(offset: np.ndarray | tuple[float, float, float]) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = offset
    return m


def scale(factors: np.ndarray | tuple[float, float, float]) -> np.ndarray:
    return np.diag([*np.asarray(factors, dtype=np.float64), 1.0])


def unit(v: np.ndarray | tuple[float, float, float]) -> np.ndarray:
    """(3,) float64: `v` / |v| for any non-zero finite `v`.

    Scaled by its largest component first: the norm of [1e-300, 0, 0] underflows to 0 and
    that of [1e300, 1e300, 0] overflows, and either way the division gave NaN.
    """
    v = np.asarray(v, dtype=np.float64)
    v = v / np.max(np.abs(v))
    return v / np.linalg.norm(v)


def rotate(axis: np.ndarray | tuple[float, float, float], angle: float) -> np.ndarray:
    """Rotation by `angle` radians about `axis` (right-handed), as glRotate does in degrees."""
    a = unit(axis)
    x, y, z = a
    c, s = np.cos(angle), np.sin(angle)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    m = np.eye(4)
    m[:3, :3] = c * np.eye(3) + s * k + (1 - c) * np.outer(a, a)
    return m


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """World -> eye space, as gluLookAt."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    with np.errstate(over="ignore"):
        f = target - eye
    if not np.all(np.isfinite(f)):  # eye and target 1e308 apart: the halves' difference fits
        f = target / 2 - eye / 2
    f = unit(f)
    s = unit(np.cross(f, unit(up)))
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def angle_at(speed: float, time: float) -> float:
    """`speed * time` radians, reduced to [0, 2 pi) before it can overflow: the product of
    two finite floats (a spin of 1e308 degrees per second at t = 1e308) may be inf, whose
    cosine is NaN. Exact (rational) arithmetic when the product is large."""
    angle = speed * time
    if math.isfinite(angle) and abs(angle) < 1e15:
        return angle
    return float((Fraction(speed) * Fraction(time)) % Fraction(math.tau))


def perspective(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    """Eye -> clip space, as gluPerspective with `fov_y` in radians."""
    f = min(1.0 / math.tan(fov_y / 2), MAX_FOCAL)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """The 3x3 inverse transpose that carries normals as `model_view` carries points.

    C-contiguous, so that code handing its memory to OpenGL sees rows, not columns.
    """
    return np.ascontiguousarray(np.linalg.inv(model_view[:3, :3]).T)
