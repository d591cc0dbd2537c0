"""The GL state a draw changes, saved on entry and restored on exit.

Drawing into a context that others draw into too (the window's HUD, the overlays, a test's
own framebuffer) must leave it as it found it; `SavedState` is the one place that knows which
state the renderer and the overlays touch.

It runs every frame, so it calls GL without pyglet's per-call glGetError (`eggscene.gl.raw`);
`Renderer.draw` checks for errors once after it.
"""

from __future__ import annotations

import ctypes

from pyglet import gl

from eggscene.gl.raw import raw

_INTS = (gl.GL_DEPTH_FUNC, gl.GL_CURRENT_PROGRAM, gl.GL_VERTEX_ARRAY_BINDING, gl.GL_FRONT_FACE)

_GET_INTEGERV = raw(gl.glGetIntegerv)
_GET_FLOATV = raw(gl.glGetFloatv)
_IS_ENABLED = raw(gl.glIsEnabled)
_VIEWPORT = raw(gl.glViewport)
_CLEAR_COLOR = raw(gl.glClearColor)
_ENABLE = raw(gl.glEnable)
_DISABLE = raw(gl.glDisable)
_DEPTH_FUNC = raw(gl.glDepthFunc)
_FRONT_FACE = raw(gl.glFrontFace)
_USE_PROGRAM = raw(gl.glUseProgram)
_BIND_VERTEX_ARRAY = raw(gl.glBindVertexArray)
_POLYGON_MODE = raw(gl.glPolygonMode)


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
        _GET_INTEGERV(gl.GL_VIEWPORT, self.viewport)
        self.clear_color = (gl.GLfloat * 4)()
        _GET_FLOATV(gl.GL_COLOR_CLEAR_VALUE, self.clear_color)
        self.depth_test = _IS_ENABLED(gl.GL_DEPTH_TEST)
        self.cull_face = _IS_ENABLED(gl.GL_CULL_FACE)
        self.ints = {}
        value = gl.GLint()
        for name in _INTS:
            _GET_INTEGERV(name, ctypes.byref(value))
            self.ints[name] = value.value
        mode = (gl.GLint * 2)()
        _GET_INTEGERV(gl.GL_POLYGON_MODE, mode)
        self.polygon_mode = mode[0]
        return self

    def __exit__(self, *_: object) -> None:
        _VIEWPORT(*self.viewport)
        _CLEAR_COLOR(*self.clear_color)
        (_ENABLE if self.depth_test else _DISABLE)(gl.GL_DEPTH_TEST)
        (_ENABLE if self.cull_face else _DISABLE)(gl.GL_CULL_FACE)
        _DEPTH_FUNC(self.ints[gl.GL_DEPTH_FUNC])
        _FRONT_FACE(self.ints[gl.GL_FRONT_FACE])
        _USE_PROGRAM(self.ints[gl.GL_CURRENT_PROGRAM])
        _BIND_VERTEX_ARRAY(self.ints[gl.GL_VERTEX_ARRAY_BINDING])
        _POLYGON_MODE(gl.GL_FRONT_AND_BACK, self.polygon_mode)
