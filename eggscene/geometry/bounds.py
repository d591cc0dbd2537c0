"""The sphere around a scene's objects: where the camera's zoom stops and where a light given
by its direction only is drawn from. Numpy only, so the controllers use it without GL."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from eggscene.scene import Scene, Shape


def box_corners(box: np.ndarray) -> np.ndarray:
    """(8, 3): the corners of the axis-aligned box (2, 3) (lowest and highest corner)."""
    return np.array(np.meshgrid(*np.asarray(box).T, indexing="ij")).reshape(3, -1).T


@functools.lru_cache(maxsize=64)
def coarse_box(shape: Shape) -> np.ndarray:
    """(2, 3) object space: the box around a coarse build of `shape` (`Shape.coarse`: close
    enough to bound the object, and a millisecond to build)."""
    positions = shape.coarse().build(np.float32).positions
    return np.stack([positions.min(axis=0), positions.max(axis=0)]).astype(np.float64)


def scene_sphere(scene: Scene) -> tuple[np.ndarray, float]:
    """(centre (3,), radius), world space, around every object at time 0; with no objects,
    the camera's target and a third of its distance from the eye."""
    corners = []
    for item in scene.draw_items():
        box = coarse_box(item.node.shape)
        local = box_corners(box)
        corners.append(local @ item.model_matrix[:3, :3].T + item.model_matrix[:3, 3])
    if not corners:
        target = np.asarray(scene.camera.target, dtype=np.float64)
        return target, float(np.linalg.norm(np.asarray(scene.camera.eye) - target)) / 3
    points = np.concatenate(corners)
    center = (points.min(axis=0) + points.max(axis=0)) / 2
    return center, max(float(np.linalg.norm(points - center, axis=1).max()), 1e-6)
