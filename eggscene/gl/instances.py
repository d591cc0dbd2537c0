"""Many nodes of one mesh drawn in one call: per-instance model-view and normal matrices.

llvmpipe pays a fixed cost per draw call, and each node's uniforms cost Python calls, so a
scene graph of a thousand equal nodes drawn one by one is bound by the calls, not by its
triangles. `Instances` keeps a vertex array that reads the mesh's own buffers (no copy of
its vertices) and one buffer of per-instance matrices, the attributes of the lit program
built with `ProgramKey.instanced` (`lit_vertex.glsl`: the model-view's columns at locations
2..5, the normal matrix's at 6..8).
"""

from __future__ import annotations

import ctypes

import numpy as np
from pyglet import gl

from eggscene.gl.buffers import GpuMesh
from eggscene.gl.raw import raw

MODEL_VIEW, NORMAL_MATRIX = 2, 6
"""The first attribute locations of the per-instance matrices (`lit_vertex.glsl`)."""

_FLOATS = 16 + 9  # a mat4 and a mat3 per instance
_BIND_VERTEX_ARRAY = raw(gl.glBindVertexArray)
_BIND_BUFFER = raw(gl.glBindBuffer)
_BUFFER_DATA = raw(gl.glBufferData)
_DRAW_ELEMENTS_INSTANCED = raw(gl.glDrawElementsInstanced)


def instance_data(model_views: np.ndarray, normal_matrices: np.ndarray) -> np.ndarray:
    """(N, 25) float32: each instance's row-major (4, 4) model-view and (3, 3) normal
    matrix as GLSL's column-major attributes read them (the transposes, flattened), the
    same floats `Program.matrix` uploads as uniforms."""
    n = len(model_views)
    return np.ascontiguousarray(np.hstack([
        np.asarray(model_views, dtype=np.float32).transpose(0, 2, 1).reshape(n, 16),
        np.asarray(normal_matrices, dtype=np.float32).transpose(0, 2, 1).reshape(n, 9),
    ]))  # fmt: skip


class Instances:
    """A mesh drawn once per row of a per-instance matrix buffer, in one draw call.

    Attributes
    ----------
    mesh : the `GpuMesh` whose vertices and indices it draws
    count : int, instances in the buffer
    upload_count : int, instance-buffer uploads so far (one per `set` with new matrices)
    """

    def __init__(self, mesh: GpuMesh) -> None:
        self.mesh = mesh
        self.count = 0
        self.upload_count = 0
        self._data: np.ndarray | None = None
        vao, vbo = gl.GLuint(), gl.GLuint()
        gl.glGenVertexArrays(1, ctypes.byref(vao))
        gl.glGenBuffers(1, ctypes.byref(vbo))
        self.vao, self.vbo = vao.value, vbo.value
        gl.glBindVertexArray(self.vao)
        mesh.bind_attributes()
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self.vbo)
        stride = _FLOATS * 4
        columns = [(MODEL_VIEW + i, 4, 4 * 4 * i) for i in range(4)]
        columns += [(NORMAL_MATRIX + i, 3, 16 * 4 + 3 * 4 * i) for i in range(3)]
        for location, size, offset in columns:
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, size, gl.GL_FLOAT, gl.GL_FALSE, stride, offset)
            gl.glVertexAttribDivisor(location, 1)
        gl.glBindVertexArray(0)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, 0)

    def set(self, data: np.ndarray) -> None:
        """Draw these instances from now on: `instance_data`'s (N, 25) float32; uploaded
        only when they differ from the last (a still frame uploads nothing)."""
        if self._data is not None and np.array_equal(data, self._data):
            return
        data = np.ascontiguousarray(data, dtype=np.float32)
        _BIND_BUFFER(gl.GL_ARRAY_BUFFER, self.vbo)
        _BUFFER_DATA(gl.GL_ARRAY_BUFFER, data.nbytes, data.ctypes.data, gl.GL_DYNAMIC_DRAW)
        _BIND_BUFFER(gl.GL_ARRAY_BUFFER, 0)
        self._data, self.count = data, len(data)
        self.upload_count += 1

    def draw(self) -> None:
        """Draw every instance (with the instanced program in use)."""
        _BIND_VERTEX_ARRAY(self.vao)
        _DRAW_ELEMENTS_INSTANCED(
            gl.GL_TRIANGLES, self.mesh.index_count, gl.GL_UNSIGNED_INT, 0, self.count
        )

    def delete(self) -> None:
        gl.glDeleteBuffers(1, (gl.GLuint * 1)(self.vbo))
        gl.glDeleteVertexArrays(1, (gl.GLuint * 1)(self.vao))
