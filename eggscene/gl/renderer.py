"""Draw a scene with its lit program in the current OpenGL context (on screen or headless).

`Renderer(scene)` compiles the scene's program (cached by `ProgramKey`) and uploads each
distinct shape's mesh once (cached by `Shape`). `draw` then only sets uniforms and issues
one draw call per run of consecutive objects that share a mesh, a material, a winding and
culling: a run of one with uniforms, a longer one instanced (`eggscene.gl.instances`, the
program's `ProgramKey.instanced` twin), which draws the same pixels in one call. Runs, not
groups: the draws keep the objects' order, so a depth tie resolves as before. Moving a
light or the camera, or spinning an object, uploads no vertex data (only, for a run, its
instances' matrices). `upload_count` counts the mesh uploads (glBufferData calls) so that
a benchmark can assert it; `draw_calls` the last frame's draw calls. The objects as drawn and
their runs are `eggscene.gl.runs`; the frame's reach from the eye (culling, the distance
limit) is `eggscene.gl.view_bounds`.

The lights' and the materials' uniforms are packed by walking `shading.lights.MEMBERS` and
`shading.materials.MEMBERS`, the tables their GLSL structs are generated from. Light
positions are world space; `draw` moves them to eye space with the view matrix only
(float64, on the CPU), so they stay put when an object spins or the camera moves; the
lights' other values are set once per scene (a program keeps its uniforms between frames).

Normals go through the normal matrix, the inverse transpose of the model-view matrix's 3x3;
flat shading does not use them: its geometry stage lights each triangle once, with its face
normal.

The uniforms are float32: the scene is drawn as `uploads.as_uploaded` gives it (colours,
attenuation and shininess clipped to float32's largest), and every value is cast with
`uploads.float32`, so that a finite value is never uploaded as inf.

Importing this module imports `pyglet.gl`, which fixes pyglet's windowing mode: for
headless use call `eggscene.gl.headless.select_headless()` (or `ensure_context()`) first.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pyglet
from pyglet import gl

from eggscene import geometry
from eggscene.geometry.bounds import box_corners
from eggscene.geometry.mesh import Mesh
from eggscene.gl.buffers import GpuMesh
from eggscene.gl.instances import Instances
from eggscene.gl.program import LitProgram
from eggscene.gl.raw import check, raw
from eggscene.gl.runs import Batch, DrawnObject, Items, Uniforms, batches, normal_matrices
from eggscene.gl.state import SavedState
from eggscene.gl.view_bounds import (
    Frame,
    box_reaches,
    eyes_outside,
    farthest_light,
    plane_reach,
    world_box,
)
from eggscene.gl.view_bounds import eye_outside as _eye_outside  # noqa: F401 - tests' old name
from eggscene.gl.view_bounds import plane_reach as _plane_reach  # noqa: F401 - tests' old name
from eggscene.scene import Material, Node, Scene, Shape
from eggscene.shading import lights, materials, uploads
from eggscene.shading.program import LIGHT_DISTANCE_LIMIT, ProgramKey

POLYGON_MODES = {"fill": gl.GL_FILL, "line": gl.GL_LINE, "point": gl.GL_POINT}

# called every frame: without pyglet's per-call glGetError; `draw` checks once at its end
_VIEWPORT = raw(gl.glViewport)
_CLEAR_COLOR = raw(gl.glClearColor)
_CLEAR = raw(gl.glClear)
_ENABLE = raw(gl.glEnable)
_DISABLE = raw(gl.glDisable)
_DEPTH_FUNC = raw(gl.glDepthFunc)
_POLYGON_MODE = raw(gl.glPolygonMode)
_CULL_FACE = raw(gl.glCullFace)
_FRONT_FACE = raw(gl.glFrontFace)


def _spins(node: Node) -> bool:
    """Whether `node` or a node below it spins (its matrices change with time)."""
    return node.spin is not None or any(_spins(child) for child in node.children)


def _values(value: object) -> np.ndarray:
    """(3,) or (1,) float32 of a vec3 or float value."""
    return uploads.float32(value).reshape(-1)


@dataclass(frozen=True, eq=False)
class _LightUniforms:
    """The enabled lights' uniforms, walked off the table `shading.lights.MEMBERS`.

    Attributes
    ----------
    per_frame : the members of `lights.PER_FRAME` the key has (eye space, set each frame)
    values : (uniform, GLSL type, float32 value) of every other member the key has, for a
        scene already `uploads.as_uploaded`
    """

    per_frame: tuple[lights.Member, ...]
    values: Uniforms

    @classmethod
    def of(cls, scene: Scene, key: ProgramKey) -> _LightUniforms:
        members = lights.members(dict(key.defines()))
        return cls(
            tuple(m for m in members if m in lights.PER_FRAME),
            tuple(
                (lights.uniform_name(i, m), m.glsl_type, _values(m.value(light)))
                for i, light in enumerate(scene.enabled_lights)
                for m in members
                if m not in lights.PER_FRAME
            ),
        )


class Renderer:
    """Draws one scene at a time in the OpenGL context current when it was made.

    Parameters
    ----------
    scene : what to draw; `set_scene` replaces it
    chunks : GLSL chunk texts by name that replace the shipped ones (tests, experiments)
    meshes : meshes to draw for some shapes instead of building them (tests)
    clamp_output : False leaves out the final clamp to [0, 1] (NaN diagnostics only)
    wide : force the scene's program to have WIDE_RANGE (True) or not (False), whatever its
        values say (tests, benchmarks); a frame beyond the distance limit is still drawn wide
    instancing : False draws every object with its own call (tests, benchmarks)

    Attributes
    ----------
    upload_count : int, mesh uploads (glBufferData calls) so far; two per distinct shape
    draw_calls : int, draw calls in the last frame: one per run of equal objects
    scene : the scene being drawn
    key : its `ProgramKey`
    drawn_key : the key of the program the last frame was drawn with: `key`, or `key` with
        `wide_range` for a frame whose lights and objects are beyond LIGHT_DISTANCE_LIMIT
    """

    def __init__(
        self,
        scene: Scene,
        chunks: Mapping[str, str] | None = None,
        clamp_output: bool = True,
        meshes: Mapping[Shape, Mesh] | None = None,
        wide: bool | None = None,
        instancing: bool = True,
    ) -> None:
        if pyglet.gl.current_context is None:
            raise RuntimeError("Renderer needs a current OpenGL context (a window or headless)")
        self.context = pyglet.gl.current_context
        self.upload_count = 0
        self.culled_draws = 0  # objects drawn with back faces culled in the last frame
        self.draw_calls = 0
        self._instancing = instancing
        self._instances: list[Instances] = []  # reused by the runs, in order
        self._chunks = dict(chunks) if chunks else None
        self._clamp_output = clamp_output
        self._wide = wide
        self._given_meshes = dict(meshes or {})
        self._programs: dict[ProgramKey, LitProgram] = {}
        self._meshes: dict[Shape, GpuMesh] = {}
        # the light values (all but the positions) each program was last given
        self._holds: dict[ProgramKey, _LightUniforms] = {}
        self.set_scene(scene)

    @property
    def program(self) -> LitProgram:
        """The compiled program of the current scene's key (a frame beyond the distance
        limit is drawn with `program_for(drawn_key)` instead)."""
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

    def mesh(self, shape: Shape) -> GpuMesh:
        """The GPU mesh `shape` is drawn with (a shape of the current scene), uploaded once
        and shared, so that the overlays draw the same vertices."""
        return self._meshes[shape]

    def has_mesh(self, shape: Shape) -> bool:
        """Whether `shape`'s mesh is uploaded already (`set_scene` would not build it)."""
        return shape in self._meshes or shape in self._given_meshes

    def set_scene(self, scene: Scene, built: Mapping[Shape, Mesh] | None = None) -> None:
        """Draw `scene` from now on (live reload): reuses cached programs and meshes, uploads
        the shapes that are new (from `built` where it has them: meshes built off this
        thread) and frees those no longer drawn."""
        key = ProgramKey.for_scene(scene, clamp_output=self._clamp_output, wide=self._wide)
        self.program_for(key)
        shapes = scene.shapes()
        for shape in shapes - self._meshes.keys():
            given = self._given_meshes.get(shape)
            given = (built or {}).get(shape) if given is None else given
            mesh = given if given is not None else geometry.build(shape, np.float32)
            self._meshes[shape] = GpuMesh(mesh)
            self.upload_count += GpuMesh.uploads
        for shape in self._meshes.keys() - shapes:
            self._meshes.pop(shape).delete()
        for instances in self._instances:  # they may read a mesh just freed
            instances.delete()
        self._instances = []
        self.scene, self.key = scene, key
        self._wide_key = dataclasses.replace(key, wide_range=True)  # for a far frame
        self.drawn_key = key
        self._uploaded = uploads.as_uploaded(scene)  # what the float32 uniforms can hold
        self._lights = _LightUniforms.of(self._uploaded, key)
        self._material_members = materials.members(dict(key.defines()))
        # what `draw` keeps from one frame to the next while nothing it depends on changed
        self._frame_cache: tuple[object, Frame] | None = None
        self._lights_cache: tuple[object, list] | None = None
        self._objects_cache: tuple[object, list[Batch]] | None = None
        self._items_cache: tuple[object, Items] | None = None
        # the clear colour is a colour of the picture too: encoded as the lit ones are
        output = scene.output if self._clamp_output else dataclasses.replace(
            scene.output, encoding="linear")
        self._background = tuple(output.encode(c) for c in self._uploaded.window.background)
        self._global_ambient = _values(self._uploaded.lighting.global_ambient)
        self._lights_move = any(
            light.orbit is not None and light.orbit.speed is not None
            for light in self._uploaded.enabled_lights
        )
        self._spins = any(_spins(node) for node in self._uploaded.objects)

    def eye_light_geometry(
        self,
        view: np.ndarray,
        light_positions: Mapping[str, object] | None = None,
        time: float = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(positions (N, 4), spot axes (N, 3)), float32, eye space, of the enabled lights
        (`shading.lights.eye_geometry`) at animation time `time` (moving orbits).

        `light_positions` maps light names to (3,) world positions that replace the scene's
        (a dragged orbit): a spot keeps aiming at its target or orbit centre, a directional
        orbit light's direction follows (`Light.travel_direction`).
        """
        overrides = dict(light_positions or {})
        unknown = overrides.keys() - {light.name for light in self.scene.lights}
        if unknown:
            raise KeyError(f"no light named {', '.join(sorted(unknown))} in the scene")
        frames = [
            lights.eye_geometry(light, view, overrides.get(light.name), time)
            for light in self.scene.enabled_lights
        ]
        positions = np.array([f[0] for f in frames], dtype=np.float64).reshape(-1, 4)
        axes = np.array([f[1] for f in frames], dtype=np.float64).reshape(-1, 3)
        # a finite float64 beyond float32 stays finite
        return uploads.float32(positions), uploads.float32(axes)

    def draw(
        self,
        size: tuple[int, int],
        time: float = 0.0,
        light_positions: Mapping[str, object] | None = None,
        camera: tuple[np.ndarray, np.ndarray] | None = None,
        polygon_mode: str = "fill",
        clear: bool = True,
        origin: tuple[int, int] = (0, 0),
    ) -> None:
        """Draw the scene into the bound framebuffer.

        Parameters
        ----------
        size : (width, height) of the viewport in pixels
        time : animation clock in seconds (spins, moving lights)
        light_positions : light name -> (3,) world position, replacing the scene's
        camera : (view (4, 4) world -> eye, projection (4, 4) eye -> clip) replacing the
            scene's camera
        polygon_mode : 'fill', 'line' or 'point'
        clear : clear colour (to the scene's background) and depth first
        origin : the viewport's lower left corner in the framebuffer (`--compare`'s right
            side); glClear ignores the viewport, so a caller drawing part of a framebuffer
            sets a scissor

        A closed mesh (the egg) is drawn with its back faces culled when the eye is outside
        its box, where that changes no pixel; otherwise nothing is culled.

        GL state that `draw` changes (viewport, clear colour, depth test and function, face
        culling, polygon mode, program, vertex array) is restored before it returns.
        """
        width, height = size
        frame = self._frame(size, camera)
        per_frame, farthest_light = self._per_frame_lights(frame, light_positions, time)
        objects = self._objects(frame, time, polygon_mode)
        # The points lit are fragments inside the view (phong) or vertices and centroids
        # anywhere in the objects' boxes (gouraud, flat)
        points = max((obj.reach for batch in objects for obj in batch.objects), default=0.0)
        if self.key.shading == "phong":
            points = min(points, frame.far_reach)
        far = farthest_light + points > LIGHT_DISTANCE_LIMIT
        key = self._wide_key if far and not self.key.wide_range else self.key
        self.drawn_key = key
        per_node = self.program_for(key)
        instanced = None  # compiled on first use: most scenes have no run of equal objects
        with SavedState():
            _VIEWPORT(*origin, width, height)
            if clear:
                _CLEAR_COLOR(*self._background, 1.0)
                _CLEAR(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
            _ENABLE(gl.GL_DEPTH_TEST)
            _DEPTH_FUNC(gl.GL_LESS)
            _POLYGON_MODE(gl.GL_FRONT_AND_BACK, POLYGON_MODES[polygon_mode])
            self._prepare(per_node, key, frame, per_frame)
            using = per_node
            _CULL_FACE(gl.GL_BACK)
            self.culled_draws = self.draw_calls = 0
            for batch in objects:
                first = batch.objects[0]
                if batch.instances is None:
                    lit = per_node
                else:
                    if instanced is None:
                        instanced_key = dataclasses.replace(key, instanced=True)
                        instanced = self.program_for(instanced_key)
                        self._prepare(instanced, instanced_key, frame, per_frame)
                    lit = instanced
                if lit is not using:
                    lit.use()
                    using = lit
                _FRONT_FACE(first.front_face)
                (_ENABLE if first.cull else _DISABLE)(gl.GL_CULL_FACE)
                self.culled_draws += first.cull * len(batch.objects)
                # flat's geometry stage reads the determinant's sign, which a run shares
                lit.matrix("u_model_view", first.model_view)
                if batch.instances is None:
                    lit.matrix("u_normal_matrix", first.normal_matrix)
                for name, glsl_type, value in first.material:
                    lit.set(name, glsl_type, value)
                (first.mesh if batch.instances is None else batch.instances).draw()
                self.draw_calls += 1
        check("Renderer.draw")

    def _prepare(
        self,
        lit: LitProgram,
        key: ProgramKey,
        frame: Frame,
        per_frame: list[tuple[str, str, np.ndarray]],
    ) -> None:
        """Use `lit` (the program of `key`) and give it the frame's uniforms."""
        lit.use()
        lit.matrix("u_projection", frame.projection)
        lit.vec3("u_global_ambient", self._global_ambient)
        for name, glsl_type, value in per_frame:
            lit.set(name, glsl_type, value)
        if self._holds.get(key) is not self._lights:  # a program keeps its uniforms
            for name, glsl_type, value in self._lights.values:
                lit.set(name, glsl_type, value)
            self._holds[key] = self._lights

    def _frame(self, size: tuple[int, int], camera: object) -> Frame:
        """The view and projection of this frame, and what follows from them, cached while
        the camera (the scene's, or the given matrices) and the size stay the same."""
        if camera is None:
            key: tuple = size
        else:
            view, projection = (np.asarray(m, dtype=np.float64) for m in camera)
            key = (size, view.tobytes(), projection.tobytes())
        if self._frame_cache is not None and self._frame_cache[0] == key:
            return self._frame_cache[1]
        if camera is None:
            width, height = size
            view = self._uploaded.camera.view_matrix()
            projection = self._uploaded.camera.projection_matrix(width / height)
        frame = Frame(
            view,
            projection.astype(np.float32),
            np.linalg.inv(view)[:3, 3],  # the eye, world space
            plane_reach(projection),
            plane_reach(projection, far=True,
                        distance=self._uploaded.camera.far if camera is None else None),
        )
        self._frame_cache = (key, frame)
        return frame

    def _per_frame_lights(
        self, frame: Frame, light_positions: Mapping[str, object] | None, time: float
    ) -> tuple[list[tuple[str, str, np.ndarray]], float]:
        """(uniform, GLSL type, float32 value) of the lights' eye-space members, and the
        farthest positioned light's distance from the eye (with the points lit, it bounds
        the light-to-point distances, beyond LIGHT_DISTANCE_LIMIT the program needs
        WIDE_RANGE); cached while the view is the same (and the time, when a light moves; no
        dragged positions)."""
        key = None
        if not light_positions:
            key = (frame, time if self._lights_move else None)
            if self._lights_cache is not None and self._lights_cache[0] == key:
                return self._lights_cache[1]
        positions, axes = self.eye_light_geometry(frame.view, light_positions, time)
        geometry_eye = dict(zip(lights.PER_FRAME, (positions, axes), strict=True))
        values = [
            (lights.uniform_name(i, member), member.glsl_type, value)
            for member in self._lights.per_frame
            for i, value in enumerate(geometry_eye[member])
        ]
        farthest = farthest_light(positions)
        if key is not None:
            self._lights_cache = (key, (values, farthest))
        return values, farthest

    def _objects(self, frame: Frame, time: float, polygon_mode: str) -> list[Batch]:
        """What each object is drawn with, in runs (`runs.batches`), cached while the view, the
        polygon mode and (when a node spins) the time are the same: a still frame does no
        per-object work."""
        key = (frame, polygon_mode, time if self._spins else None)
        if self._objects_cache is not None and self._objects_cache[0] == key:
            return self._objects_cache[1]
        items = self._items(time)
        if not items.meshes:
            self._objects_cache = (key, [])
            return []
        model_views = frame.view @ items.models  # (N, 4, 4) object -> eye space
        # A mirroring transform (negative scale) turns the triangles' counter-clockwise
        # winding clockwise on screen: the front faces (for culling) are then the clockwise
        # ones. Flat shading's face normal checks the same sign itself.
        mirrored = np.linalg.det(model_views[:, :3, :3]) < 0
        # Culling a closed mesh seen from outside changes no pixel and halves llvmpipe's
        # frame (the back faces are never shaded); wireframe and points show every edge, as
        # in the earlier labs.
        cull = items.closed & (polygon_mode == "fill")
        if cull.any():
            cull &= eyes_outside(items.boxes, frame.eye, frame.reach)
        reaches = box_reaches(items.corners, model_views)
        model_views32 = model_views.astype(np.float32)
        objects = [
            DrawnObject(mesh, gl.GL_CW if m else gl.GL_CCW, bool(c), float(r), mv, n, material)
            for mesh, m, c, r, mv, n, material in zip(
                items.meshes, mirrored, cull, reaches, model_views32, normal_matrices(model_views),
                items.materials, strict=True)
        ]  # fmt: skip
        runs, self._instances = batches(objects, self._instancing, self._instances)
        self._objects_cache = (key, runs)
        return runs

    def _items(self, time: float) -> Items:
        """The objects at `time` as `Items`, cached while no node spins or the time is the
        same."""
        key = time if self._spins else None
        if self._items_cache is not None and self._items_cache[0] == key:
            return self._items_cache[1]
        materials: dict[tuple, tuple] = {}

        def uniforms(node: Node) -> tuple:
            sides = (node.material, node.back_material if self.key.two_sided else None)
            if sides not in materials:
                material = self._material(node.material)
                if self.key.two_sided:
                    material += self._material(node.back_material or node.material, back=True)
                materials[sides] = material
            return materials[sides]

        drawn = self._uploaded.draw_items(time)
        meshes = tuple(self._meshes[item.node.shape] for item in drawn)
        items = Items(
            meshes,
            tuple(uniforms(item.node) for item in drawn),
            np.array([item.model_matrix for item in drawn]).reshape(-1, 4, 4),
            np.array([world_box(mesh.bounds, item.model_matrix)
                      for mesh, item in zip(meshes, drawn, strict=True)]).reshape(-1, 2, 3),
            np.array([box_corners(mesh.bounds) for mesh in meshes]).reshape(-1, 8, 3),
            np.array([mesh.closed for mesh in meshes], dtype=bool),
        )  # fmt: skip
        self._items_cache = (key, items)
        return items

    def _material(self, material: Material, back: bool = False) -> Uniforms:
        """(uniform, GLSL type, float32 value) of each member of `shading.materials.MEMBERS`
        the program has, for one side, as uploaded: the shininess limited by the preset and
        at most float32's largest (inf would make pow(1, n) NaN)."""
        limited = self._uploaded.lighting.limited(material)
        return tuple(
            (materials.uniform_name(m, back), m.glsl_type, _values(m.value(limited)))
            for m in self._material_members
        )

    def delete(self) -> None:
        """Free the programs and buffers (in this renderer's context)."""
        for instances in self._instances:
            instances.delete()
        self._instances = []
        for mesh in self._meshes.values():
            mesh.delete()
        for program in self._programs.values():
            program.delete()
        self._meshes.clear()
        self._programs.clear()
