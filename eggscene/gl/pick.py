"""Picking in the window: the depth under the cursor read back from the framebuffer, and
that window point unprojected into the world with the frame's view and projection."""

from __future__ import annotations

import numpy as np
from pyglet import gl

BACKGROUND_DEPTH = 1.0  # the cleared depth: nothing was drawn at that pixel


def read_depth(x: int, y: int) -> float:
    """The bound framebuffer's depth in [0, 1] at window pixel (x, y) (bottom-left origin);
    read after the scene is drawn and before the buffers are swapped."""
    depth = (gl.GLfloat * 1)()
    gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
    gl.glReadPixels(int(x), int(y), 1, 1, gl.GL_DEPTH_COMPONENT, gl.GL_FLOAT, depth)
    return float(depth[0])


def unproject(
    x: float, y: float, depth: float, size: tuple[int, int], view: np.ndarray,
    projection: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """(3,) float64, world space: the point drawn at window pixel (x, y) (bottom-left origin,
    the pixel's centre at +0.5) with window depth `depth`, in a viewport of `size`."""
    width, height = size
    ndc = np.array([2 * (x + 0.5) / width - 1, 2 * (y + 0.5) / height - 1, 2 * depth - 1, 1.0])
    world = np.linalg.inv(projection @ view) @ ndc  # homogeneous, world space
    return world[:3] / world[3]
