"""The triangle mesh that every shape builds and the renderer uploads."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eggscene.options import NORMAL_MODES

__all__ = ["NORMAL_MODES", "Mesh", "with_normal_mode"]


@dataclass(frozen=True, eq=False)
class Mesh:
    """An indexed triangle mesh.

    Attributes
    ----------
    positions : (V, 3) float array, object space
    normals : (V, 3) float array, object space, unit length
    triangles : (T, 3) uint32, counter-clockwise seen from outside
    closed : the triangles enclose a volume (watertight, consistently wound), so from any
        point outside it the back faces are hidden behind front faces and may be culled
    """

    positions: np.ndarray
    normals: np.ndarray
    triangles: np.ndarray
    closed: bool = False

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.triangles.shape[0])

    def face_normals(self) -> np.ndarray:
        """(T, 3) unit normals of the triangles, from their winding."""
        p = self.positions.astype(np.float64)
        a, b, c = (p[self.triangles[:, i]] for i in range(3))
        n = np.cross(b - a, c - a)
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return n / np.where(length > 0, length, 1.0)


def with_normal_mode(mesh: Mesh, mode: str) -> Mesh:
    """Return `mesh` with its normals replaced as `mode` says.

    `analytic` keeps the mesh as built; `none` gives every vertex (0, 0, 1), which is what
    OpenGL uses when glNormal is never called (the exercise's Fig. 3); `faceted` unwelds the
    triangles so that each carries its own face normal.
    """
    if mode == "analytic":
        return mesh
    dtype = mesh.positions.dtype
    if mode == "none":
        normals = np.zeros_like(mesh.positions)
        normals[:, 2] = 1
        return Mesh(mesh.positions, normals, mesh.triangles, mesh.closed)
    if mode == "faceted":
        flat = mesh.triangles.reshape(-1)
        positions = mesh.positions[flat]
        normals = np.repeat(mesh.face_normals(), 3, axis=0).astype(dtype)
        triangles = np.arange(flat.size, dtype=np.uint32).reshape(-1, 3)
        return Mesh(positions, normals, triangles, mesh.closed)
    raise ValueError(f"unknown normals mode {mode!r}; expected one of {NORMAL_MODES}")
