"""The GL state a draw changes, saved on entry and restored on exit.

Drawing into a context that others draw into too (the window's HUD, the overlays, a test's
own framebuffer) must leave it as it found it; `SavedState` is the one place that knows which
state the renderer and the overlays touch.
"""

from __future__ import annotations

import ctypes

from pyglet import gl

_INTS = (gl.GL_DEPTH_FUNC, gl.GL_CURRENT_PROGRAM, gl.GL_VERTEX_ARRAY_BINDING, gl.GL_FRONT_FACE)


class SavedState:
    """Saves the viewport, clear colour, depth test and function, face culling and winding,
    polygon mode, program and vertex array; restores them on exit.

    Examples
    --------
    >>> with SavedState():          # doctest: +SKIP
    ...     gl.glEnable(gl.GL_DEPTH_TEST)
    """

    def __enter__(self) -> SavedState:
        self.viewport = (gl.GLint * 4)()
        gl.glGetIntegerv(gl.GL_VIEWPORT, self.viewport)
        self.clear_color = (gl.GLfloat * 4)()
        gl.glGetFloatv(gl.GL_COLOR_CLEAR_VALUE, self.clear_color)
        self.depth_test = gl.glIsEnabled(gl.GL_DEPTH_TEST)
        self.cull_face = gl.glIsEnabled(gl.GL_CULL_FACE)
        self.ints = {}
        for name in _INTS:
            value = gl.GLint()
            gl.glGetIntegerv(name, ctypes.byref(value))
            self.ints[name] = value.value
        mode = (gl.GLint * 2)()
        gl.glGetIntegerv(gl.GL_POLYGON_MODE, mode)
        self.polygon_mode = mode[0]
        return self

    def __exit__(self, *_: object) -> None:
        gl.glViewport(*self.viewport)
        gl.glClearColor(*self.clear_color)
        (gl.glEnable if self.depth_test else gl.glDisable)(gl.GL_DEPTH_TEST)
        (gl.glEnable if self.cull_face else gl.glDisable)(gl.GL_CULL_FACE)
        gl.glDepthFunc(self.ints[gl.GL_DEPTH_FUNC])
        gl.glFrontFace(self.ints[gl.GL_FRONT_FACE])
        gl.glUseProgram(self.ints[gl.GL_CURRENT_PROGRAM])
        gl.glBindVertexArray(self.ints[gl.GL_VERTEX_ARRAY_BINDING])
        gl.glPolygonMode(gl.GL_FRONT_AND_BACK, self.polygon_mode)
