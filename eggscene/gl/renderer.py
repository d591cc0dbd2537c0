"""Draw a scene with its lit program in the current OpenGL context (on screen or headless).

`Renderer(scene)` compiles the scene's program (cached by `ProgramKey`) and uploads each
distinct shape's mesh once (cached by `Shape`). `draw` then only sets uniforms and issues
one draw call per object: moving a light or the camera, or spinning an object, uploads no
vertex data. `upload_count` counts the buffer uploads (glBufferData calls) so that a
benchmark can assert it.

Light positions are world space; `draw` moves them to eye space with the view matrix only
(float64, on the CPU), so they stay put when an object spins or the camera moves. Normals go
through the normal matrix, the inverse transpose of the model-view matrix's 3x3; flat shading
does not use them: its geometry stage lights each triangle once, with its face normal.

The uniforms are float32: the scene is drawn as `uploads.as_uploaded` gives it (colours,
attenuation and shininess clipped to float32's largest), and every value is cast with
`uploads.float32`, so that a finite value is never uploaded as inf.

Importing this module imports `pyglet.gl`, which fixes pyglet's windowing mode: for
headless use call `eggscene.gl.headless.select_headless()` (or `ensure_context()`) first.
"""

from __future__ import annotations

import ctypes
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pyglet
from pyglet import gl
from pyglet.graphics.shader import Shader, ShaderException, ShaderProgram

from eggscene import geometry
from eggscene.geometry import transform
from eggscene.geometry.mesh import Mesh
from eggscene.scene import Material, Scene, Shape
from eggscene.shading import uploads
from eggscene.shading.assemble import ShaderSource
from eggscene.shading.assemble import program_sources as _program_sources
from eggscene.shading.diagnostics import format_compile_error
from eggscene.shading.program import ProgramKey, ShaderError

POLYGON_MODES = {"fill": gl.GL_FILL, "line": gl.GL_LINE, "point": gl.GL_POINT}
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


class GpuMesh:
    """A mesh in a vertex array: interleaved positions and normals (float32), uint32 indices.

    Attribute 0 is the position, 1 the normal (object space), as `lit_vertex.glsl` declares.
    """

    def __init__(self, mesh: Mesh) -> None:
        vertices = np.ascontiguousarray(
            np.hstack([mesh.positions, mesh.normals]), dtype=np.float32
        )  # (V, 6)
        indices = np.ascontiguousarray(mesh.triangles, dtype=np.uint32)  # (T, 3)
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
        stride = 6 * 4
        for location, offset in ((0, 0), (1, 12)):
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, 3, gl.GL_FLOAT, gl.GL_FALSE, stride, offset)
        gl.glBindVertexArray(0)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, 0)

    uploads = 2  # glBufferData calls per mesh

    def draw(self) -> None:
        gl.glBindVertexArray(self.vao)
        gl.glDrawElements(gl.GL_TRIANGLES, self.index_count, gl.GL_UNSIGNED_INT, 0)

    def delete(self) -> None:
        gl.glDeleteBuffers(2, (gl.GLuint * 2)(self.vbo, self.ibo))
        gl.glDeleteVertexArrays(1, (gl.GLuint * 1)(self.vao))


def _rgb(values: object) -> np.ndarray:
    """(N, 3) float32 of a scene's values (colours, attenuation coefficients)."""
    return uploads.float32(values).reshape(-1, 3)


@dataclass(frozen=True, eq=False)
class _LightArrays:
    """The enabled lights' fixed uniforms, (N, 3) float32 each, in the scene's order (of a
    scene already `uploads.as_uploaded`)."""

    names: tuple[str, ...]
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    attenuation: np.ndarray

    @classmethod
    def of(cls, scene: Scene) -> _LightArrays:
        lights = scene.enabled_lights
        return cls(
            tuple(light.name for light in lights),
            _rgb([light.ambient for light in lights]),
            _rgb([light.diffuse for light in lights]),
            _rgb([light.specular for light in lights]),
            _rgb(
                [
                    (a.constant, a.linear, a.quadratic)
                    for a in (light.attenuation for light in lights)
                ]
            ),
        )


class _SavedState:
    """Saves the GL state `draw` changes and restores it on exit."""

    def __enter__(self) -> _SavedState:
        self.viewport = (gl.GLint * 4)()
        gl.glGetIntegerv(gl.GL_VIEWPORT, self.viewport)
        self.clear_color = (gl.GLfloat * 4)()
        gl.glGetFloatv(gl.GL_COLOR_CLEAR_VALUE, self.clear_color)
        self.depth_test = gl.glIsEnabled(gl.GL_DEPTH_TEST)
        self.cull_face = gl.glIsEnabled(gl.GL_CULL_FACE)
        self.ints = {}
        for name in (
            gl.GL_DEPTH_FUNC,
            gl.GL_CURRENT_PROGRAM,
            gl.GL_VERTEX_ARRAY_BINDING,
            gl.GL_FRONT_FACE,
        ):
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


def _near_plane_reach(projection: np.ndarray) -> float:
    """How far from the eye the near plane's rectangle reaches (its corner distance), read
    off a perspective projection: near = P23 / (P22 - 1), tan(fov / 2) = 1 / P11."""
    p = projection
    near = p[2, 3] / (p[2, 2] - 1.0)
    return float(abs(near) * np.sqrt(1.0 + 1.0 / p[1, 1] ** 2 + 1.0 / p[0, 0] ** 2))


def _eye_outside(bounds: np.ndarray, model: np.ndarray, eye: np.ndarray, margin: float) -> bool:
    """Whether the world-space `eye` is more than `margin` outside the world-space box around
    the object-space `bounds` moved by `model`: then nothing the near plane cuts off can
    open a closed mesh to the eye, and its back faces are all hidden."""
    corners = np.array(np.meshgrid(*bounds.T, indexing="ij")).reshape(3, -1).T  # (8, 3)
    world = corners @ model[:3, :3].T + model[:3, 3]
    low, high = world.min(axis=0) - margin, world.max(axis=0) + margin
    return bool(np.any(eye < low) or np.any(eye > high))


def _normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """(3, 3) float32; zero for a singular model-view (its normals light nothing)."""
    try:
        return transform.normal_matrix(model_view).astype(np.float32)
    except np.linalg.LinAlgError:
        return np.zeros((3, 3), dtype=np.float32)


class Renderer:
    """Draws one scene at a time in the OpenGL context current when it was made.

    Parameters
    ----------
    scene : what to draw; `set_scene` replaces it
    chunks : GLSL chunk texts by name that replace the shipped ones (tests, experiments)
    meshes : meshes to draw for some shapes instead of building them (tests)
    clamp_output : False leaves out the final clamp to [0, 1] (NaN diagnostics only)

    Attributes
    ----------
    upload_count : int, buffer uploads (glBufferData calls) so far; two per distinct shape
    scene : the scene being drawn
    key : its `ProgramKey`
    """

    def __init__(
        self,
        scene: Scene,
        chunks: Mapping[str, str] | None = None,
        clamp_output: bool = True,
        meshes: Mapping[Shape, Mesh] | None = None,
    ) -> None:
        if pyglet.gl.current_context is None:
            raise RuntimeError("Renderer needs a current OpenGL context (a window or headless)")
        self.context = pyglet.gl.current_context
        self.upload_count = 0
        self.culled_draws = 0  # objects drawn with back faces culled in the last frame
        self._chunks = dict(chunks) if chunks else None
        self._clamp_output = clamp_output
        self._given_meshes = dict(meshes or {})
        self._programs: dict[ProgramKey, LitProgram] = {}
        self._meshes: dict[Shape, GpuMesh] = {}
        self.set_scene(scene)

    @property
    def program(self) -> LitProgram:
        """The compiled program the current scene is drawn with."""
        return self._programs[self.key]

    @property
    def program_count(self) -> int:
        """How many distinct programs have been compiled (and are cached)."""
        return len(self._programs)

    def program_for(self, key: ProgramKey) -> LitProgram:
        """The program for `key`, compiled on first use and cached."""
        if key not in self._programs:
            self._programs[key] = LitProgram.compile(key, self._chunks)
        return self._programs[key]

    def set_scene(self, scene: Scene) -> None:
        """Draw `scene` from now on (live reload): reuses cached programs and meshes, uploads
        the shapes that are new and frees those no longer drawn."""
        key = ProgramKey.for_scene(scene, clamp_output=self._clamp_output)
        self.program_for(key)
        shapes = scene.shapes()
        for shape in shapes - self._meshes.keys():
            given = self._given_meshes.get(shape)
            mesh = given if given is not None else geometry.build(shape, np.float32)
            self._meshes[shape] = GpuMesh(mesh)
            self.upload_count += GpuMesh.uploads
        for shape in self._meshes.keys() - shapes:
            self._meshes.pop(shape).delete()
        self.scene, self.key = scene, key
        self._uploaded = uploads.as_uploaded(scene)  # what the float32 uniforms can hold
        self._lights = _LightArrays.of(self._uploaded)

    def light_positions_eye(
        self, view: np.ndarray, light_positions: Mapping[str, object] | None = None
    ) -> np.ndarray:
        """(N, 3) float32 eye-space positions of the enabled lights.

        `light_positions` maps light names to (3,) world positions that replace the scene's.
        """
        overrides = dict(light_positions or {})
        unknown = overrides.keys() - {light.name for light in self.scene.lights}
        if unknown:
            raise KeyError(f"no light named {', '.join(sorted(unknown))} in the scene")
        world = np.array(
            [
                overrides.get(light.name, light.world_position())
                for light in self.scene.enabled_lights
            ],
            dtype=np.float64,
        ).reshape(-1, 3)
        eye = world @ view[:3, :3].T + view[:3, 3]  # eye space, float64
        return uploads.float32(eye)  # a finite float64 beyond float32 stays finite

    def draw(
        self,
        size: tuple[int, int],
        time: float = 0.0,
        light_positions: Mapping[str, object] | None = None,
        camera: tuple[np.ndarray, np.ndarray] | None = None,
        polygon_mode: str = "fill",
        clear: bool = True,
    ) -> None:
        """Draw the scene into the bound framebuffer.

        Parameters
        ----------
        size : (width, height) of the viewport in pixels
        time : animation clock in seconds (spins)
        light_positions : light name -> (3,) world position, replacing the scene's
        camera : (view (4, 4) world -> eye, projection (4, 4) eye -> clip) replacing the
            scene's camera
        polygon_mode : 'fill', 'line' or 'point'
        clear : clear colour (to the scene's background) and depth first

        A closed mesh (the egg) is drawn with its back faces culled when the eye is outside
        its box, where that changes no pixel; otherwise nothing is culled.

        GL state that `draw` changes (viewport, clear colour, depth test and function, face
        culling, polygon mode, program, vertex array) is restored before it returns.
        """
        width, height = size
        scene = self._uploaded
        if camera is None:
            view = scene.camera.view_matrix()
            projection = scene.camera.projection_matrix(width / height)
        else:
            view, projection = (np.asarray(m, dtype=np.float64) for m in camera)
        lit = self.program
        with _SavedState():
            gl.glViewport(0, 0, width, height)
            if clear:
                gl.glClearColor(*scene.window.background, 1.0)
                gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
            gl.glEnable(gl.GL_DEPTH_TEST)
            gl.glDepthFunc(gl.GL_LESS)
            gl.glPolygonMode(gl.GL_FRONT_AND_BACK, POLYGON_MODES[polygon_mode])
            lit.program.use()
            lit.matrix("u_projection", projection.astype(np.float32))
            lit.vec3("u_global_ambient", _rgb(scene.lighting.global_ambient))
            lit.vec3("u_light_position", self.light_positions_eye(view, light_positions))
            lit.vec3("u_light_ambient", self._lights.ambient)
            lit.vec3("u_light_diffuse", self._lights.diffuse)
            lit.vec3("u_light_specular", self._lights.specular)
            lit.vec3("u_light_attenuation", self._lights.attenuation)
            gl.glCullFace(gl.GL_BACK)
            eye = np.linalg.inv(view)[:3, 3]  # world space
            reach = _near_plane_reach(projection)
            self.culled_draws = 0
            for item in scene.draw_items(time):
                model_view = view @ item.model_matrix  # object -> eye space
                mesh = self._meshes[item.node.shape]
                # A mirroring transform (negative scale) turns the triangles' counter-clockwise
                # winding clockwise on screen: the front faces (for culling) are then the
                # clockwise ones. Flat shading's face normal checks the same sign itself.
                mirrored = np.linalg.det(model_view[:3, :3]) < 0
                gl.glFrontFace(gl.GL_CW if mirrored else gl.GL_CCW)
                # Culling a closed mesh seen from outside changes no pixel and halves
                # llvmpipe's frame (the back faces are never shaded); wireframe and points
                # show every edge, as in the earlier labs.
                cull = (
                    mesh.closed
                    and polygon_mode == "fill"
                    and _eye_outside(mesh.bounds, item.model_matrix, eye, reach)
                )
                (gl.glEnable if cull else gl.glDisable)(gl.GL_CULL_FACE)
                self.culled_draws += cull
                lit.matrix("u_model_view", model_view.astype(np.float32))
                lit.matrix("u_normal_matrix", _normal_matrix(model_view))
                self._set_material(lit, item.node.material)
                mesh.draw()

    def _set_material(self, lit: LitProgram, material: Material) -> None:
        lit.vec3("u_ka", _rgb(material.ambient))
        lit.vec3("u_kd", _rgb(material.diffuse))
        lit.vec3("u_ks", _rgb(material.specular))
        lit.vec3("u_ke", _rgb(material.emission))
        # as_uploaded's material: n <= float32's largest (inf would make pow(1, n) NaN)
        lit.float("u_shininess", self._uploaded.lighting.shininess(material))

    def delete(self) -> None:
        """Free the programs and buffers (in this renderer's context)."""
        for mesh in self._meshes.values():
            mesh.delete()
        for program in self._programs.values():
            program.delete()
        self._meshes.clear()
        self._programs.clear()
