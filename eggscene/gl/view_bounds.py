"""How far a frame reaches from the eye: the camera's planes, the objects' boxes, the lights.

`Renderer.draw` needs these bounds each frame for two choices that change no pixel: whether
a closed mesh's back faces may be culled (the eye outside its box by more than the near
plane's reach), and whether the frame's light-to-point distances may pass
LIGHT_DISTANCE_LIMIT (then it is drawn with WIDE_RANGE). Plain numpy, float64, no GL: kept
apart from the renderer so that the arithmetic reads on its own (`web/page.js` mirrors
`eye_outside` and `plane_reach`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eggscene.geometry.bounds import box_corners


@dataclass(frozen=True, eq=False)
class Frame:
    """A frame's camera: view (4, 4) float64, projection (4, 4) float32, the eye (3,) world
    space and how far from the eye the near and the far plane reach (`plane_reach`)."""

    view: np.ndarray
    projection: np.ndarray
    eye: np.ndarray
    reach: float
    far_reach: float


def plane_reach(projection: np.ndarray, far: bool = False, distance: float | None = None) -> float:
    """How far from the eye the near (or far) plane's rectangle reaches (its corner
    distance), read off a perspective projection: near = P23 / (P22 - 1), far = P23 /
    (P22 + 1), tan(fov / 2) = 1 / P11; or from the plane's `distance` when it is known (P22
    + 1 cancels badly once far / near passes about 1e15)."""
    p = projection
    if distance is None:
        denominator = p[2, 2] + (1.0 if far else -1.0)
        if denominator == 0.0:  # a far plane so far that float64's P22 is -1: beyond any limit
            return math.inf
        distance = p[2, 3] / denominator
    return float(abs(distance) * np.sqrt(1.0 + 1.0 / p[1, 1] ** 2 + 1.0 / p[0, 0] ** 2))


def world_box(bounds: np.ndarray, model: np.ndarray) -> np.ndarray:
    """(2, 3) float64, the world-space box around the object-space `bounds` moved by `model`."""
    world = box_corners(bounds) @ model[:3, :3].T + model[:3, 3]
    return np.stack([world.min(axis=0), world.max(axis=0)])


def eye_outside(bounds: np.ndarray, model: np.ndarray, eye: np.ndarray, margin: float) -> bool:
    """Whether the world-space `eye` is more than `margin` outside the world-space box around
    the object-space `bounds` moved by `model`: then nothing the near plane cuts off can
    open a closed mesh to the eye, and its back faces are all hidden."""
    return bool(eyes_outside(world_box(bounds, model)[None], eye, margin)[0])


def eyes_outside(boxes: np.ndarray, eye: np.ndarray, margin: float) -> np.ndarray:
    """(N,) bool, `eye_outside` for (N, 2, 3) world boxes at once."""
    low, high = boxes[:, 0] - margin, boxes[:, 1] + margin
    return np.any(eye < low, axis=1) | np.any(eye > high, axis=1)


def box_reaches(corners: np.ndarray, model_views: np.ndarray) -> np.ndarray:
    """(N,) float64, how far from the eye each object's box reaches: the farthest of its
    (N, 8, 3) object-space `corners` moved to eye space by its (N, 4, 4) model-view (the
    farthest point it can light)."""
    eye_corners = corners @ model_views[:, :3, :3].transpose(0, 2, 1)
    eye_corners += model_views[:, None, :3, 3]
    return np.linalg.norm(eye_corners, axis=2).max(axis=1)


def farthest_light(positions: np.ndarray) -> float:
    """The farthest positioned light's distance from the eye, of (N, 4) eye-space positions
    (w = 0, directional, has no distance); 0.0 for none."""
    located = positions[positions[:, 3] != 0, :3].astype(np.float64)
    return float(np.linalg.norm(located, axis=1).max()) if len(located) else 0.0
