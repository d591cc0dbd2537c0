"""The student's `light_term` evaluated directly on many inputs, on the GPU: one point per
input, drawn into its own pixel of a float framebuffer and read back (the grader's probe).

The inputs are vertex attributes, 12 vec4 per input, in the order `probe_vertex.glsl`
declares them: light position; ambient + constant; diffuse + linear; specular + quadratic;
spot_direction + cos_cutoff; ka + exponent; kd + shininess; ks; ke; P; N; V (each vec3 in
xyz, w unused where no scalar is named).
"""

from __future__ import annotations

import ctypes
import math
from typing import TYPE_CHECKING

import numpy as np

from eggscene.gl.headless import Offscreen, ensure_context
from eggscene.shading.assemble import assemble
from eggscene.shading.program import ProgramKey

if TYPE_CHECKING:
    from eggscene.gl.program import Program

ATTRIBUTES = 12
"""vec4 attributes per input."""

WIDTH = 256
"""Pixels a row of the probe's framebuffer."""


def probe_key(name: str, text: str) -> ProgramKey:
    """The key whose defines the probe is built with: one light, every member on."""
    return ProgramKey(num_lights=1, function=(name, text))


def compile_probe(name: str, text: str) -> Program:
    """The probe program around the student's `text` (named `name` in its errors).

    Raises
    ------
    ShaderError
        for a file that does not compile, located in it (`my_light.glsl:4: ...`)
    """
    ensure_context()  # before pyglet.gl is imported: headless (EGL) unless a window exists
    from eggscene.gl.program import Program

    key = probe_key(name, text)
    sources = (assemble(key, "vertex", entry="probe_vertex"),
               assemble(key, "fragment", entry="probe_fragment"))  # fmt: skip
    return Program(sources, (), optional=("u_width", "u_height"))


def evaluate(program: Program, inputs: np.ndarray) -> np.ndarray:
    """light_term on each input: (N, 12, 4) float32 inputs -> (N, 3) float32 values, NaN and
    infinity as the shader computed them."""
    from pyglet import gl

    inputs = np.ascontiguousarray(inputs, dtype=np.float32)
    count = len(inputs)
    if inputs.shape[1:] != (ATTRIBUTES, 4):
        raise ValueError(f"inputs of shape {inputs.shape}: expected (N, {ATTRIBUTES}, 4)")
    height = max(16, math.ceil(count / WIDTH))
    target = Offscreen((WIDTH, height), float_target=True)
    vao, vbo = gl.GLuint(), gl.GLuint()
    gl.glGenVertexArrays(1, ctypes.byref(vao))
    gl.glGenBuffers(1, ctypes.byref(vbo))
    previous, used, vertex_array = gl.GLint(), gl.GLint(), gl.GLint()
    gl.glGetIntegerv(gl.GL_FRAMEBUFFER_BINDING, ctypes.byref(previous))
    # the renderer takes its program and vertex array to stay bound between its frames
    gl.glGetIntegerv(gl.GL_CURRENT_PROGRAM, ctypes.byref(used))
    gl.glGetIntegerv(gl.GL_VERTEX_ARRAY_BINDING, ctypes.byref(vertex_array))
    depth, blend = gl.glIsEnabled(gl.GL_DEPTH_TEST), gl.glIsEnabled(gl.GL_BLEND)
    try:
        gl.glBindVertexArray(vao.value)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, vbo.value)
        gl.glBufferData(gl.GL_ARRAY_BUFFER, inputs.nbytes, inputs.ctypes.data, gl.GL_STATIC_DRAW)
        stride = ATTRIBUTES * 16
        for i in range(ATTRIBUTES):
            gl.glEnableVertexAttribArray(i)
            offset = ctypes.c_void_p(16 * i)
            gl.glVertexAttribPointer(i, 4, gl.GL_FLOAT, gl.GL_FALSE, stride, offset)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        gl.glViewport(0, 0, WIDTH, height)
        gl.glDisable(gl.GL_DEPTH_TEST)
        gl.glDisable(gl.GL_BLEND)
        gl.glClearColor(0.0, 0.0, 0.0, 0.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT)
        program.use()
        program.integer("u_width", WIDTH)
        program.integer("u_height", height)
        gl.glDrawArrays(gl.GL_POINTS, 0, count)
        gl.glFinish()
        pixels = target.read()  # top row first
    finally:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, previous.value)
        gl.glBindVertexArray(vertex_array.value)
        gl.glUseProgram(used.value)
        for capability, was in ((gl.GL_DEPTH_TEST, depth), (gl.GL_BLEND, blend)):
            (gl.glEnable if was else gl.glDisable)(capability)
        gl.glDeleteBuffers(1, ctypes.byref(vbo))
        gl.glDeleteVertexArrays(1, ctypes.byref(vao))
        target.close()
    return pixels[::-1].reshape(-1, 3)[:count].copy()
