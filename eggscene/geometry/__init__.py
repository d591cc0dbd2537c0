"""Shapes as meshes: pure numpy, no GL, and nothing of the scene format.

Each kind of shape (`eggscene.scene.shapes`) builds its mesh with the module here that it
needs, imported only when a scene draws it, so an egg-only scene never imports (or builds)
the teapot.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from eggscene.geometry.mesh import Mesh

if TYPE_CHECKING:
    from eggscene.scene.shape import Shape


def build(shape: Shape, dtype: type = np.float32) -> Mesh:
    """The mesh of `shape` in object space, as the renderer uploads it (`Shape.build`)."""
    return shape.build(dtype)
