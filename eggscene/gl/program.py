"""The lit program in GL: compiling a key's GLSL, its uniform locations and setters.

A compile error is a `ShaderError` naming the chunk and line, with the chunk's numbered lines
around the fault (`eggscene.shading.diagnostics`).
"""

from __future__ import annotations

import ctypes
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from pyglet import gl
from pyglet.graphics.shader import Shader, ShaderException, ShaderProgram

from eggscene.shading.assemble import ShaderSource
from eggscene.shading.assemble import program_sources as _program_sources
from eggscene.shading.diagnostics import format_compile_error
from eggscene.shading.program import ProgramKey, ShaderError

_FLOAT_P = ctypes.POINTER(gl.GLfloat)

# Uniforms the renderer sets; those a program does not use have location -1, which GL ignores.
_UNIFORMS = (
    "u_model_view", "u_projection", "u_normal_matrix",
    "u_ka", "u_kd", "u_ks", "u_ke", "u_shininess", "u_global_ambient",
    "u_light_position", "u_light_ambient", "u_light_diffuse", "u_light_specular",
    "u_light_attenuation",
)  # fmt: skip


def _driver_log(error: ShaderException) -> str:
    """The driver's info log inside pyglet's compile-error message."""
    text = str(error)
    marker = "shader: \n"
    return text.split(marker, 1)[1] if marker in text else text


def _compile_stage(source: ShaderSource) -> Shader:
    try:
        return Shader(source.text, source.stage)
    except ShaderException:
        pass
    # Recompile without #line directives: the log then has physical line numbers, which
    # `source.origins` maps to chunks on every driver (Mesa drops #line's source numbers).
    try:
        Shader(source.flat_text, source.stage)
    except ShaderException as error:
        raise ShaderError(format_compile_error(source, _driver_log(error))) from None
    raise ShaderError(f"the {source.stage} stage failed to compile only with #line directives")


@dataclass
class LitProgram:
    """A linked lit program and its uniform locations (-1: not used by this program)."""

    key: ProgramKey
    program: ShaderProgram
    locations: dict[str, int]

    @classmethod
    def compile(cls, key: ProgramKey, chunks: Mapping[str, str] | None = None) -> LitProgram:
        # vertex and fragment, and for flat shading a geometry stage between them
        shaders = tuple(_compile_stage(source) for source in _program_sources(key, chunks))
        try:
            program = ShaderProgram(*shaders)
        except ShaderException as error:
            raise ShaderError(f"GLSL link error:\n{error}") from None
        locations = {name: gl.glGetUniformLocation(program.id, name.encode()) for name in _UNIFORMS}
        return cls(key, program, locations)

    def vec3(self, name: str, values: np.ndarray) -> None:
        """Set a vec3 or vec3[] uniform from (3,) or (N, 3) float32 values."""
        location = self.locations[name]
        if location >= 0 and values.size:
            gl.glUniform3fv(location, values.size // 3, values.ctypes.data_as(_FLOAT_P))

    def matrix(self, name: str, m: np.ndarray) -> None:
        """Set a mat3 or mat4 uniform from a row-major (3, 3) or (4, 4) float32 array."""
        location = self.locations[name]
        if location < 0:
            return
        setter = gl.glUniformMatrix4fv if m.shape == (4, 4) else gl.glUniformMatrix3fv
        setter(location, 1, gl.GL_TRUE, m.ctypes.data_as(_FLOAT_P))

    def float(self, name: str, value: float) -> None:
        location = self.locations[name]
        if location >= 0:
            gl.glUniform1f(location, value)

    def delete(self) -> None:
        self.program.delete()
