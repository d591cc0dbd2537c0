"""A mesh on the GPU: one vertex array with its vertex and index buffers."""

from __future__ import annotations

import ctypes

import numpy as np
from pyglet import gl

from eggscene.geometry.mesh import Mesh
from eggscene.gl.raw import raw

_BIND_VERTEX_ARRAY = raw(gl.glBindVertexArray)
_DRAW_ELEMENTS = raw(gl.glDrawElements)
_DRAW_ELEMENTS_INSTANCED = raw(gl.glDrawElementsInstanced)

POSITION, NORMAL = 0, 1
"""The attribute locations of every program that draws a `GpuMesh` (`lit_vertex.glsl`,
the overlays)."""


class GpuMesh:
    """A mesh in a vertex array: interleaved positions and normals (float32), uint32 indices.

    Attribute `POSITION` (0) is the position, `NORMAL` (1) the normal, both object space.

    Attributes
    ----------
    vertex_count, index_count : int
    closed : the mesh's `closed` (back faces may be culled from outside)
    bounds : (2, 3) float64, the lowest and highest corner of its box, object space
    """

    uploads = 2  # glBufferData calls per mesh

    def __init__(self, mesh: Mesh) -> None:
        vertices = np.ascontiguousarray(
            np.hstack([mesh.positions, mesh.normals]), dtype=np.float32
        )  # (V, 6)
        indices = np.ascontiguousarray(mesh.triangles, dtype=np.uint32)  # (T, 3)
        self.vertex_count = mesh.vertex_count
        self.index_count = int(indices.size)
        self.closed = mesh.closed
        p = mesh.positions.astype(np.float64)
        self.bounds = np.stack([p.min(axis=0), p.max(axis=0)])  # (2, 3) object space
        ids = (gl.GLuint * 2)()
        vao = gl.GLuint()
        gl.glGenVertexArrays(1, ctypes.byref(vao))
        gl.glGenBuffers(2, ids)
        self.vao, self.vbo, self.ibo = vao.value, ids[0], ids[1]
        gl.glBindVertexArray(self.vao)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self.vbo)
        gl.glBufferData(
            gl.GL_ARRAY_BUFFER, vertices.nbytes, vertices.ctypes.data, gl.GL_STATIC_DRAW
        )
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self.ibo)
        gl.glBufferData(
            gl.GL_ELEMENT_ARRAY_BUFFER, indices.nbytes, indices.ctypes.data, gl.GL_STATIC_DRAW
        )
        self.bind_attributes()
        gl.glBindVertexArray(0)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, 0)

    def bind_attributes(self) -> None:
        """Point the bound vertex array's `POSITION` and `NORMAL` and its index buffer at
        this mesh's buffers (another vertex array may draw the same vertices: instancing)."""
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self.vbo)
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self.ibo)
        stride = 6 * 4
        for location, offset in ((POSITION, 0), (NORMAL, 12)):
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, 3, gl.GL_FLOAT, gl.GL_FALSE, stride, offset)

    def draw(self) -> None:
        """Draw its triangles (with the program in use)."""
        _BIND_VERTEX_ARRAY(self.vao)  # each frame: unchecked (Renderer.draw checks once)
        _DRAW_ELEMENTS(gl.GL_TRIANGLES, self.index_count, gl.GL_UNSIGNED_INT, 0)

    def draw_instanced(self, count: int) -> None:
        """Draw its triangles `count` times, `gl_InstanceID` 0 to count - 1 (with the
        program in use)."""
        _BIND_VERTEX_ARRAY(self.vao)  # each frame: unchecked (the caller checks once)
        _DRAW_ELEMENTS_INSTANCED(gl.GL_TRIANGLES, self.index_count, gl.GL_UNSIGNED_INT, 0,
                                 count)  # fmt: skip

    def draw_points(self) -> None:
        """Draw each vertex once, as a point (with the program in use; the normals overlay
        makes a segment of each)."""
        gl.glBindVertexArray(self.vao)
        gl.glDrawArrays(gl.GL_POINTS, 0, self.vertex_count)

    def delete(self) -> None:
        gl.glDeleteBuffers(2, (gl.GLuint * 2)(self.vbo, self.ibo))
        gl.glDeleteVertexArrays(1, (gl.GLuint * 1)(self.vao))
