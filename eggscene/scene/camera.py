"""The camera: where it looks from and how it projects."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from eggscene.scene.control import Control
from eggscene.scene.options import Vec3

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Camera:
    eye: Vec3 = (0.0, 0.0, 20.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = math.radians(70.0)
    near: float = 1.0
    far: float = 100.0
    control: Control | None = None

    def view_matrix(self) -> np.ndarray:
        """World -> eye space."""
        from eggscene.geometry import transform

        return transform.look_at(self.eye, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Eye -> clip space for a viewport of width / height = `aspect`."""
        from eggscene.geometry import transform

        return transform.perspective(self.fov_y, aspect, self.near, self.far)
