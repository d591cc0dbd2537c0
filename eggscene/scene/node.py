"""Scene-graph nodes and the shapes they draw."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.scene.material import Material
from eggscene.scene.options import Vec3

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Rotation:
    axis: Vec3 = (0.0, 1.0, 0.0)
    angle: float = 0.0  # radians


@dataclass(frozen=True)
class Spin:
    axis: Vec3 = (0.0, 1.0, 0.0)
    speed: float = 0.0  # radians per second


@dataclass(frozen=True)
class Shape:
    """What a node draws: `kind` egg or teapot, `resolution`, `normals`, and `size` (teapot)."""

    kind: str
    resolution: int
    normals: str = "analytic"
    size: float = 1.0


@dataclass(frozen=True)
class Node:
    """A scene-graph node; its transform is T(position) R(rotation) R(spin t) S(scale)."""

    name: str
    shape: Shape | None = None
    material: Material = field(default_factory=Material)
    position: Vec3 = (0.0, 0.0, 0.0)
    rotation: Rotation = field(default_factory=Rotation)
    scale: Vec3 = (1.0, 1.0, 1.0)
    spin: Spin | None = None
    children: tuple[Node, ...] = ()

    def local_matrix(self, time: float = 0.0) -> np.ndarray:
        """Object -> parent space at animation time `time` seconds."""
        from eggscene.geometry import transform

        m = transform.translate(self.position) @ transform.rotate(
            self.rotation.axis, self.rotation.angle
        )
        if self.spin is not None:
            m = m @ transform.rotate(self.spin.axis, self.spin.speed * time)
        return m @ transform.scale(self.scale)
