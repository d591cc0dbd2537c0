"""Shader programs in GL: compiling, linking, the uniforms a program must have, and setters.

`Program` is the one idiom for every program eggscene draws with (the lit program, the
overlays'): it is given the uniforms its GLSL must use and looks each one up once; a uniform
the linked program lacks is a `ShaderError` naming it, not a location of -1 that every later
glUniform call would silently ignore. `LitProgram` is the lit program of a `ProgramKey`, whose
`uniforms()` says what it must have.

A compile error is a `ShaderError` naming the chunk and line, with the chunk's numbered lines
around the fault (`eggscene.shading.diagnostics`).
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable, Mapping, Sequence

import numpy as np
from pyglet import gl
from pyglet.graphics.shader import Shader, ShaderException, ShaderProgram

from eggscene.gl.raw import raw
from eggscene.shading.assemble import ShaderSource, program_sources
from eggscene.shading.diagnostics import format_compile_error
from eggscene.shading.program import ProgramKey, ShaderError

_FLOAT_P = ctypes.POINTER(gl.GLfloat)
# Uniforms are set each frame: without pyglet's per-call glGetError (see `eggscene.gl.raw`;
# `Renderer.draw` checks once per frame).
_SETTERS = {  # (setter, floats each)
    "vec4": (raw(gl.glUniform4fv), 4),
    "vec3": (raw(gl.glUniform3fv), 3),
    "float": (raw(gl.glUniform1fv), 1),
}
_USE_PROGRAM = raw(gl.glUseProgram)
_UNIFORM_1F = raw(gl.glUniform1f)
_UNIFORM_1I = raw(gl.glUniform1i)
_MATRIX_4 = raw(gl.glUniformMatrix4fv)
_MATRIX_3 = raw(gl.glUniformMatrix3fv)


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


def check_compiles(source: ShaderSource) -> None:
    """Compile `source` and throw the shader away: a located `ShaderError` when the driver
    refuses it. Mesa compiles `#version 300 es` here too (ARB_ES3_compatibility), as the
    page exporter checks the student's function in WebGL2's language."""
    _compile_stage(source).delete()


def inline_source(name: str, stage: str, text: str) -> ShaderSource:
    """A stage given as one text (no chunks, no includes), named `name` in its errors."""
    lines = text.split("\n")
    origins = tuple((name, i) for i in range(1, len(lines) + 1))
    return ShaderSource(stage, text, (name,), origins, {name: text})


def active_uniforms(program_id: int) -> set[str]:
    """The names of a linked program's active uniforms, as glGetUniformLocation takes them:
    an array of a basic type by its bare name (``u_x`` for ``u_x[0]``), a struct member
    with its element (``u_s[1].m``)."""
    count = gl.GLint()
    gl.glGetProgramiv(program_id, gl.GL_ACTIVE_UNIFORMS, ctypes.byref(count))
    names = set()
    for index in range(count.value):
        size, kind = gl.GLint(), gl.GLenum()
        buffer = ctypes.create_string_buffer(256)
        gl.glGetActiveUniform(program_id, index, 256, None, size, kind, buffer)
        name = buffer.value.decode()
        names.add(name[: -len("[0]")] if name.endswith("[0]") else name)
    return names


class Program:
    """A linked program and the locations of the uniforms it must have.

    Parameters
    ----------
    sources : its stages, in pipeline order
    uniforms : the uniforms its GLSL must use, as glGetUniformLocation names them
    optional : uniforms it is given when it has them (a student's function may leave any
        member out, and the driver then drops its uniform)

    Raises
    ------
    ShaderError
        for a stage that does not compile (with the chunk, the line and the lines around
        it), a program that does not link, or a uniform in `uniforms` that the linked
        program does not have (not used where it should be, or optimised out)
    """

    def __init__(
        self, sources: Sequence[ShaderSource], uniforms: Iterable[str],
        optional: Iterable[str] = (),
    ) -> None:
        shaders = tuple(_compile_stage(source) for source in sources)
        try:
            self.program = ShaderProgram(*shaders)
        except ShaderException as error:
            raise ShaderError(f"GLSL link error:\n{error}") from None
        names = tuple(uniforms)
        self.locations = {
            name: gl.glGetUniformLocation(self.program.id, name.encode()) for name in names
        }
        # location -> the value last set through this object: a program keeps its uniforms,
        # so setting the same value again is skipped (set them through these setters only)
        self._set: dict[int, object] = {}
        for name in optional:
            location = gl.glGetUniformLocation(self.program.id, name.encode())
            if location >= 0:
                self.locations[name] = location
        missing = [name for name in names if self.locations[name] < 0]
        if missing:
            self.program.delete()
            raise ShaderError(
                f"the linked program ({', '.join(s.stage for s in sources)}) has no active "
                f"uniform {', '.join(missing)}: its GLSL does not use it where it should, or "
                "it may have been optimised out by the driver"
            )

    def use(self) -> None:
        _USE_PROGRAM(self.program.id)

    def _unchanged(self, location: int, value: object) -> bool:
        """Whether `value` is what `location` was last set to; else remember it."""
        if self._set.get(location) == value:
            return True
        self._set[location] = value
        return False

    def set(self, name: str, glsl_type: str, values: np.ndarray) -> None:
        """Set a uniform of `glsl_type` ('vec4', 'vec3' or 'float'), or an array of them, from
        float32 `values`: (3,) or (N, 3) for vec3, (1,) or (N,) for float.

        A name this program does not have is skipped: its key left that code out (no u_ks
        in a program without specular)."""
        location = self.locations.get(name)
        if location is not None and values.size:
            if self._unchanged(location, (glsl_type, values.tobytes())):
                return
            setter, size = _SETTERS[glsl_type]
            setter(location, values.size // size, values.ctypes.data_as(_FLOAT_P))

    def vec3(self, name: str, values: np.ndarray) -> None:
        """Set a vec3 or vec3[] uniform from (3,) or (N, 3) float32 values (as `set`)."""
        self.set(name, "vec3", values)

    def float(self, name: str, value: float) -> None:
        """Set a float uniform (skipped as `set`)."""
        location = self.locations.get(name)
        if location is not None and not self._unchanged(location, ("f", value)):
            _UNIFORM_1F(location, value)

    def integer(self, name: str, value: int) -> None:
        """Set an int uniform (skipped as `set`)."""
        location = self.locations.get(name)
        if location is not None and not self._unchanged(location, ("i", value)):
            _UNIFORM_1I(location, value)

    def matrix(self, name: str, m: np.ndarray) -> None:
        """Set a mat3 or mat4 uniform from a row-major (3, 3) or (4, 4) float32 array, or
        an array of them from (N, 3, 3) or (N, 4, 4) (skipped as `set`)."""
        location = self.locations.get(name)
        if location is None or self._unchanged(location, (m.shape, m.tobytes())):
            return
        setter, size = (_MATRIX_4, 16) if m.shape[-2:] == (4, 4) else (_MATRIX_3, 9)
        setter(location, m.size // size, gl.GL_TRUE, m.ctypes.data_as(_FLOAT_P))

    def delete(self) -> None:
        self.program.delete()


class LitProgram(Program):
    """The lit program of `key`: its stages assembled from the chunks, and every uniform of
    `key.uniforms()` checked to be there."""

    def __init__(self, key: ProgramKey, chunks: Mapping[str, str] | None = None) -> None:
        # vertex and fragment, and for flat shading a geometry stage between them
        super().__init__(program_sources(key, chunks), key.uniforms(), key.optional_uniforms())
        self.key = key

    @classmethod
    def compile(cls, key: ProgramKey, chunks: Mapping[str, str] | None = None) -> LitProgram:
        return cls(key, chunks)
