"""What the app draws over the lit scene: light markers and normals as line segments (GL).

Both are unlit, drawn with the same view and projection as the scene and with depth test; the
part of a marker hidden by an object is drawn as its edges only (an outline), so a light behind
the egg reads as behind it, neither gone nor dimmed. A marker's shape says the light's type:
an octahedron for a point light, an octahedron and a cone opening along the axis for a spot,
an arrow along the light's travel direction for a directional one (from its orbit point, or
for one given by its direction only, from outside the scene's bounding sphere towards it).
Each shape is uploaded once; a frame sets uniforms only. They use small programs of their own
(the renderer's program lights meshes) in the renderer's idiom: a `Program` whose uniforms are
checked when it links, `GpuMesh` buffers and `SavedState`. The normals are drawn from the
renderer's own mesh of each shape (a geometry stage turns each vertex into a segment), so no
shape is built or uploaded twice.

The shapes, where each marker stands and the figures' arrows and arcs are computed without GL
in `eggscene.gl.overlay_shapes`; this module uploads and draws them.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager

import numpy as np
from pyglet import gl

from eggscene.geometry.bounds import scene_sphere
from eggscene.geometry.mesh import Mesh
from eggscene.gl.buffers import GpuMesh
from eggscene.gl.overlay_shapes import (
    ARROW_LENGTH,
    MARKER_FRAGMENT,
    MARKER_UNIFORMS,
    MARKER_VERTEX,
    MAX_MARKERS,
    NORMAL_LENGTH,
    SPHERE_DIM,
    Orbit,
    arrow,
    fig2_length,
    fig5_angles,
    fig5_wireframe,
    frame,
    in_view,
    marker_color,
    marker_scale,
    normal_step,
    octahedron,
    placement,
    spot_marker,
    thin_arrow,
)
from eggscene.gl.program import Program, inline_source
from eggscene.gl.renderer import Renderer
from eggscene.gl.state import SavedState
from eggscene.scene import Scene

_ARC_VERTEX = """#version 330 core
// Fig. 5: one static strip of parameters t in [0, 1], drawn once per arc (instanced): arc i
// is a circle's arc, or the segment from its centre along x when its sweep is 0.
#define MAX_ARCS %d
layout(location = 0) in vec3 a_position;  // x: t
uniform mat4 u_view_projection;      // world -> clip space
uniform vec4 u_arc_center[MAX_ARCS]; // xyz: world space; w: the radius, world units
uniform vec4 u_arc_x[MAX_ARCS];      // xyz: unit, angle 0 (or the segment); w: start, radians
uniform vec4 u_arc_y[MAX_ARCS];      // xyz: unit, angle pi/2; w: sweep, radians (0: segment)
uniform vec3 u_arc_color[MAX_ARCS];
flat out vec3 v_color;
void main() {
    vec4 c = u_arc_center[gl_InstanceID];
    vec4 x = u_arc_x[gl_InstanceID];
    vec4 y = u_arc_y[gl_InstanceID];
    float t = a_position.x;
    float a = x.w + t * y.w;
    vec3 p = y.w == 0.0 ? c.xyz + t * c.w * x.xyz
                        : c.xyz + c.w * (cos(a) * x.xyz + sin(a) * y.xyz);
    gl_Position = u_view_projection * vec4(p, 1.0);
    v_color = u_arc_color[gl_InstanceID];
}
"""
_ARC_FRAGMENT = """#version 330 core
flat in vec3 v_color;
out vec4 color;
void main() { color = vec4(v_color, 1.0); }
"""
MAX_ARCS = 48
"""Arcs per instanced draw: 3 vec4s and a vec3 each, 196 uniform vectors with the matrix, inside
the 256 that every OpenGL 3.3 vertex stage has."""
_ARC_UNIFORMS = ("u_view_projection", "u_arc_center", "u_arc_x", "u_arc_y", "u_arc_color")
ARC_STEPS = 96  # segments of a full circle's strip
HIDDEN_DIM = 0.45  # Fig. 5's radii and arcs where the scene hides them, of the light's colour

_NORMAL_VERTEX = """#version 330 core
layout(location = 0) in vec3 a_position;  // object space, the renderer's mesh
layout(location = 1) in vec3 a_normal;    // object space
out vec3 v_position;
out vec3 v_normal;
void main() { v_position = a_position; v_normal = a_normal; }
"""
_NORMAL_GEOMETRY = """#version 330 core
// Each vertex, drawn as a point, becomes a segment from the surface along its normal.
layout(points) in;
layout(line_strip, max_vertices = 2) out;
in vec3 v_position[];  // object space
in vec3 v_normal[];    // object space
uniform mat4 u_model;           // object -> world space
uniform mat3 u_normal_world;    // object -> world space for normals (inverse transpose)
uniform mat4 u_view_projection; // world -> clip space
uniform float u_length;         // world units
uniform int u_step;             // every u_step-th vertex only (dense meshes)
out vec3 g_color;
void main() {
    vec3 n = u_normal_world * v_normal[0];  // world space
    if (gl_PrimitiveIDIn % u_step != 0 || dot(n, n) == 0.0) {
        return;
    }
    n = normalize(n);
    vec3 p = (u_model * vec4(v_position[0], 1.0)).xyz;  // world space
    g_color = 0.5 + 0.5 * n;
    gl_Position = u_view_projection * vec4(p, 1.0);
    EmitVertex();
    g_color = 0.5 + 0.5 * n;
    gl_Position = u_view_projection * vec4(p + u_length * n, 1.0);
    EmitVertex();
    EndPrimitive();
}
"""
_NORMAL_FRAGMENT = """#version 330 core
in vec3 g_color;
out vec4 color;
void main() { color = vec4(g_color, 1.0); }
"""
_NORMAL_UNIFORMS = (
    "u_model", "u_normal_world", "u_view_projection", "u_length", "u_step"
)  # fmt: skip


@contextmanager
def _hidden_parts(outline: bool = False) -> Iterator[None]:
    """Draw only where the scene is already nearer (the hidden parts), writing no depth, as
    edges when `outline`; after it, depth-tested filled drawing as usual (the visible parts)."""
    gl.glDepthMask(gl.GL_FALSE)
    gl.glDepthFunc(gl.GL_GREATER)
    if outline:
        gl.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_LINE)
    try:
        yield
    finally:
        gl.glDepthMask(gl.GL_TRUE)
        gl.glDepthFunc(gl.GL_LEQUAL)
        if outline:
            gl.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_FILL)


class Overlays:
    """Light markers and normals for the scenes of one GL context."""

    def __init__(self) -> None:
        self._markers = Program(
            (
                inline_source("marker_vertex", "vertex", MARKER_VERTEX),
                inline_source(
                    "marker_fragment",
                    "fragment",
                    MARKER_FRAGMENT,
                ),
            ),
            MARKER_UNIFORMS,
        )
        self._shapes = {
            "point": GpuMesh(octahedron()),
            "spot": GpuMesh(spot_marker()),
            "directional": GpuMesh(arrow()),
        }
        self._fig2 = GpuMesh(thin_arrow())
        self._spheres: dict[int, tuple[Scene, tuple[np.ndarray, float]]] = {}
        # Compiled at their first use: the first frame (markers only) waits for neither.
        self._normal_program: Program | None = None
        self._arc_program: Program | None = None
        self._arc_strip: GpuMesh | None = None

    @property
    def _normals(self) -> Program:
        if self._normal_program is None:
            self._normal_program = Program(
                (
                    inline_source("normal_vertex", "vertex", _NORMAL_VERTEX),
                    inline_source("normal_geometry", "geometry", _NORMAL_GEOMETRY),
                    inline_source("normal_fragment", "fragment", _NORMAL_FRAGMENT),
                ),
                _NORMAL_UNIFORMS,
            )
        return self._normal_program

    @property
    def _arcs(self) -> Program:
        if self._arc_program is None:
            self._arc_program = Program(
                (
                    inline_source("arc_vertex", "vertex", _ARC_VERTEX % MAX_ARCS),
                    inline_source("arc_fragment", "fragment", _ARC_FRAGMENT),
                ),
                _ARC_UNIFORMS,
            )
            t = np.linspace(0.0, 1.0, ARC_STEPS + 1, dtype=np.float32)
            strip = np.column_stack([t, np.zeros_like(t), np.zeros_like(t)])
            self._arc_strip = GpuMesh(Mesh(strip, strip.copy(), np.array([[0, 1, 2]], np.uint32)))
        return self._arc_program

    @property
    def _strip(self) -> GpuMesh:
        self._arcs  # noqa: B018 - made with the program
        return self._arc_strip

    def draw_markers(
        self,
        scene: Scene,
        light_positions: Mapping[str, np.ndarray],
        view: np.ndarray,
        projection: np.ndarray,
    ) -> None:
        """Each light's marker in its colour (see the module): at its position (world space),
        the dragged one from `light_positions` if there is one, turned along its direction."""
        eye = np.linalg.inv(view)[:3, 3]  # world space
        scale = marker_scale(scene.camera.fov_y)  # per unit of depth
        program = self._markers
        placed = []
        for light in scene.lights:
            center, rotation, size = placement(light, light_positions.get(light.name), eye,
                                               scale, lambda: self._sphere(scene))  # fmt: skip
            seen = in_view(center, view, projection)  # out of the picture: at its edge
            size *= float(np.linalg.norm(seen - eye)) / max(float(np.linalg.norm(center - eye)),
                                                            1e-9)  # fmt: skip
            placed.append((light, (seen, rotation, size)))
        shapes = [(self._shapes[light.type],
                   (*seen, size), rotation,
                   (*marker_color(light.diffuse, light.enabled),
                    0.0 if light.type == "point" else 1.0))
                  for light, (seen, rotation, size) in placed]  # fmt: skip
        runs = _instances(shapes)
        with _depth_tested():
            program.use()
            program.matrix("u_view_projection", _f32(projection @ view))
            program.vec3("u_eye", _f32(eye))
            # First what is hidden behind the objects, as the marker's edges only and without
            # writing depth: a light behind the egg reads as behind it, not as gone or dimmed.
            # Then the visible part, filled, over it.
            with _hidden_parts(outline=True):
                self._draw_instances(runs)
            self._draw_instances(runs)

    def _draw_instances(self, runs: list[tuple[GpuMesh, tuple[np.ndarray, ...]]]) -> None:
        """Each run of `_instances`: its shape drawn once per instance, one draw a run (of at
        most MAX_MARKERS)."""
        program = self._markers
        for mesh, (centers, frames, colors) in runs:
            program.set("u_center", "vec4", centers)
            program.matrix("u_frame", frames)
            program.set("u_color", "vec4", colors)
            mesh.draw_instanced(len(centers))

    def draw_fig2(
        self, point: np.ndarray, arrows: list, fov_y: float, view: np.ndarray,
        projection: np.ndarray,
    ) -> None:  # fmt: skip
        """Fig. 2's `arrows` (`fig2_arrows`) from `point` (world space): uniforms only, the
        arrow uploaded once, all arrows one instanced draw a pass. Depth-tested as the
        markers are (what the scene hides is outlined), the filled pass pulled towards the
        eye by a polygon offset so that the surface they stand on never covers their feet."""
        eye = np.linalg.inv(view)[:3, 3]  # world space
        size = fig2_length(point, eye, fov_y) / ARROW_LENGTH
        program = self._markers
        runs = _instances([(self._fig2, (*point, size), frame(direction), (*color, 1.0))
                           for _, direction, color in arrows])  # fmt: skip
        with _depth_tested():
            program.use()
            program.matrix("u_view_projection", _f32(projection @ view))
            program.vec3("u_eye", _f32(eye))
            with _hidden_parts(outline=True):
                self._draw_instances(runs)
            gl.glEnable(gl.GL_POLYGON_OFFSET_FILL)
            gl.glPolygonOffset(-2.0, -64.0)
            self._draw_instances(runs)
            gl.glDisable(gl.GL_POLYGON_OFFSET_FILL)

    def draw_fig5(self, orbits: list[Orbit], view: np.ndarray, projection: np.ndarray) -> None:
        """The exercise's Fig. 5 for each of `orbits`, (centre (3,) world space, radius,
        azimuth, elevation (radians), colour): the orbit's sphere as a thin wireframe, the
        radius to the light and its foot in the horizontal plane, the azimuth arc (from +x
        towards +z, on the sphere's equator) and the elevation arc (up the meridian from the
        foot to the light), both on the sphere through the light so that the object at the
        centre does not swallow them. Depth-tested as the markers are: what the scene hides
        of the radii and the arcs is drawn first, dimmed (`HIDDEN_DIM`), the visible part over
        it in the light's colour; the sphere's wireframe only where it is seen. Uniforms only,
        and one instanced draw per pass (`_draw_arcs`); the arcs are `overlay_shapes`'."""
        program = self._arcs
        with _depth_tested():
            program.use()
            program.matrix("u_view_projection", _f32(projection @ view))
            self._draw_arcs([(*arc, tuple(SPHERE_DIM * c for c in color))
                             for center, radius, _azimuth, _elevation, color in orbits
                             for arc in fig5_wireframe(center, radius)])  # fmt: skip
            # The radii and the angles: hidden parts dimmed, without writing depth, then the
            # visible parts over them.
            angles = [fig5_angles(center, radius, azimuth, elevation)
                      for center, radius, azimuth, elevation, _color in orbits]  # fmt: skip
            with _hidden_parts():
                self._draw_arcs([(*arc, tuple(HIDDEN_DIM * c for c in orbit[4]))
                                 for orbit, arcs in zip(orbits, angles, strict=True)
                                 for arc in arcs])  # fmt: skip
            self._draw_arcs([(*arc, orbit[4]) for orbit, arcs in zip(orbits, angles, strict=True)
                             for arc in arcs])  # fmt: skip

    def _draw_arcs(self, arcs: list[tuple]) -> None:
        """Draw `arcs`, each an `overlay_shapes.Arc` and its colour (3,), MAX_ARCS to an
        instanced draw of the one static strip."""
        program = self._arcs
        gl.glBindVertexArray(self._strip.vao)
        for first in range(0, len(arcs), MAX_ARCS):
            part = arcs[first : first + MAX_ARCS]
            rows = np.array(
                [(*c, r, *x, start, *y, sweep, *color) for c, r, x, y, start, sweep, color in part],
                dtype=np.float32,
            )
            program.set("u_arc_center", "vec4", np.ascontiguousarray(rows[:, 0:4]))
            program.set("u_arc_x", "vec4", np.ascontiguousarray(rows[:, 4:8]))
            program.set("u_arc_y", "vec4", np.ascontiguousarray(rows[:, 8:12]))
            program.set("u_arc_color", "vec3", np.ascontiguousarray(rows[:, 12:15]))
            gl.glDrawArraysInstanced(gl.GL_LINE_STRIP, 0, ARC_STEPS + 1, len(part))

    def _sphere(self, scene: Scene) -> tuple[np.ndarray, float]:
        """`scene_sphere(scene)`, computed once per scene object (a reload makes a new one)."""
        cached = self._spheres.get(id(scene))
        if cached is None or cached[0] is not scene:
            self._spheres = {id(scene): (scene, scene_sphere(scene))}
            cached = self._spheres[id(scene)]
        return cached[1]

    def draw_normals(
        self, renderer: Renderer, time: float, view: np.ndarray, projection: np.ndarray
    ) -> None:
        """Each vertex normal of the renderer's scene as a short segment, coloured by its
        world direction (n/2 + 1/2), from the meshes the renderer draws."""
        program = self._normals
        with _depth_tested():
            program.use()
            program.matrix("u_view_projection", _f32(projection @ view))
            for item in renderer.scene.draw_items(time):
                mesh = renderer.mesh(item.node.shape)
                m3 = item.model_matrix[:3, :3]
                scale = abs(np.linalg.det(m3)) ** (1 / 3)
                if scale == 0:
                    continue
                diagonal = float(np.linalg.norm(mesh.bounds[1] - mesh.bounds[0]))
                program.matrix("u_model", _f32(item.model_matrix))
                program.matrix("u_normal_world", _f32(np.linalg.inv(m3).T))
                program.float("u_length", NORMAL_LENGTH * diagonal * scale)
                program.integer("u_step", normal_step(mesh.vertex_count))
                mesh.draw_points()

    def delete(self) -> None:
        """Free the programs and the markers' buffers (in this context)."""
        self._markers.delete()
        for mesh in self._shapes.values():
            mesh.delete()
        self._fig2.delete()
        for made in (self._normal_program, self._arc_program, self._arc_strip):
            if made is not None:
                made.delete()


def _f32(values: object) -> np.ndarray:
    return np.ascontiguousarray(values, dtype=np.float32)


def _instances(
    shapes: list[tuple[GpuMesh, tuple[float, ...], np.ndarray, tuple[float, ...]]],
) -> list[tuple[GpuMesh, tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """(mesh, centre and size (4,), frame (3, 3), colour and shading (4,)) of each marker,
    in drawing order, as runs of consecutive instances of one mesh, each at most
    MAX_MARKERS long, with their uniforms as float32 arrays: (mesh, (centres (N, 4),
    frames (N, 3, 3), colours (N, 4))). Drawn in that order, as one draw each did before."""
    runs: list[tuple[GpuMesh, list]] = []
    for mesh, center, rotation, color in shapes:
        if not runs or runs[-1][0] is not mesh or len(runs[-1][1]) == MAX_MARKERS:
            runs.append((mesh, []))
        runs[-1][1].append((center, rotation, color))
    return [(mesh, (_f32([c for c, _, _ in part]), _f32([r for _, r, _ in part]),
                    _f32([k for _, _, k in part])))
            for mesh, part in runs]  # fmt: skip


class _depth_tested(SavedState):  # noqa: N801 - used as a statement: `with _depth_tested():`
    """Depth test on (less-or-equal, so a segment at the surface shows) for the duration;
    the state as it was afterwards, the program and vertex array included."""

    def __enter__(self) -> _depth_tested:
        super().__enter__()
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LEQUAL)
        return self
