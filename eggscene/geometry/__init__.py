"""Shapes as meshes: pure numpy, no GL.

`build` imports each shape's module only when a scene draws it, so an egg-only scene never
imports (or builds) the teapot.
"""

from __future__ import annotations

import importlib

import numpy as np

from eggscene.geometry.mesh import Mesh
from eggscene.scene import Shape


def build(shape: Shape, dtype: type = np.float32) -> Mesh:
    """The mesh of `shape` in object space, as the renderer uploads it."""
    if shape.kind == "mesh":  # eggscene.geometry.mesh is the Mesh class's module
        from eggscene.geometry import meshfile

        return meshfile.mesh(shape, dtype=dtype)
    module = importlib.import_module(f"eggscene.geometry.{shape.kind}")
    if shape.kind == "teapot":
        return module.mesh(shape.resolution, size=shape.size, normals=shape.normals, dtype=dtype)
    if shape.kind == "parametric":
        return module.mesh(shape, dtype=dtype)
    return module.mesh(shape.resolution, normals=shape.normals, dtype=dtype)


def vertex_count(shape: Shape) -> int:
    """The vertices `build(shape)` uploads, at most (`Shape.vertex_count`, without building)."""
    return shape.vertex_count()
