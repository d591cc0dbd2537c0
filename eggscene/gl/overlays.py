"""What the app draws over the lit scene: light markers and normals as line segments (GL).

Both are unlit, drawn with the same view and projection as the scene and with depth test, so
a light behind the egg is hidden by it as it would be. They use small programs of their own
(the renderer's program lights meshes) in the renderer's idiom: a `Program` whose uniforms are
checked when it links, `GpuMesh` buffers and `SavedState`. The normals are drawn from the
renderer's own mesh of each shape (a geometry stage turns each vertex into a segment), so no
shape is built or uploaded twice.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from pyglet import gl

from eggscene.geometry.mesh import Mesh
from eggscene.gl.buffers import GpuMesh
from eggscene.gl.program import Program, inline_source
from eggscene.gl.renderer import Renderer
from eggscene.gl.state import SavedState
from eggscene.scene import Scene

MARKER_SIZE = 0.025  # marker radius as a fraction of the view's height at the light's depth
NORMAL_LENGTH = 0.04  # normal segment length as a fraction of the object's diagonal
MAX_NORMALS = 20_000  # more would be a solid brush; dense meshes show every k-th vertex

_MARKER_VERTEX = """#version 330 core
layout(location = 0) in vec3 a_position;  // the unit octahedron
uniform mat4 u_view_projection;  // world -> clip space
uniform vec3 u_center;  // world space
uniform float u_size;  // world units
void main() { gl_Position = u_view_projection * vec4(u_center + u_size * a_position, 1.0); }
"""
_MARKER_FRAGMENT = """#version 330 core
uniform vec3 u_color;
out vec4 color;
void main() { color = vec4(u_color, 1.0); }
"""
_MARKER_UNIFORMS = ("u_view_projection", "u_center", "u_size", "u_color")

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


def _octahedron() -> Mesh:
    """An octahedron of radius 1: small, cheap, reads as a point from any side. (No face
    culling, so the winding does not matter.)"""
    corners = np.array(
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)], dtype=np.float32
    )
    triangles = np.array(
        [(x, y, z) for x in (0, 1) for y in (2, 3) for z in (4, 5)], dtype=np.uint32
    )
    return Mesh(corners, corners.copy(), triangles, closed=True)


def marker_color(diffuse: tuple[float, float, float], enabled: bool) -> tuple[float, ...]:
    """The light's own colour, so that the marker says which light it is; a light with no
    diffuse colour gets grey, a disabled one a third of its colour."""
    color = np.asarray(diffuse, dtype=np.float64)
    if color.max() <= 0:
        color = np.full(3, 0.5)
    color = np.clip(color / color.max(), 0, 1)
    return tuple(float(c) for c in (color if enabled else color / 3))


def normal_step(vertex_count: int) -> int:
    """Every how many vertices a normal is drawn: at most `MAX_NORMALS` per mesh."""
    return max(1, math.ceil(vertex_count / MAX_NORMALS))


class Overlays:
    """Light markers and normals for the scenes of one GL context."""

    def __init__(self) -> None:
        self._markers = Program(
            (
                inline_source("marker_vertex", "vertex", _MARKER_VERTEX),
                inline_source("marker_fragment", "fragment", _MARKER_FRAGMENT),
            ),
            _MARKER_UNIFORMS,
        )
        self._normals = Program(
            (
                inline_source("normal_vertex", "vertex", _NORMAL_VERTEX),
                inline_source("normal_geometry", "geometry", _NORMAL_GEOMETRY),
                inline_source("normal_fragment", "fragment", _NORMAL_FRAGMENT),
            ),
            _NORMAL_UNIFORMS,
        )
        self._octahedron = GpuMesh(_octahedron())

    def draw_markers(
        self,
        scene: Scene,
        light_positions: Mapping[str, np.ndarray],
        view: np.ndarray,
        projection: np.ndarray,
    ) -> None:
        """A small octahedron in each light's colour at its position (world space)."""
        eye = np.linalg.inv(view)[:3, 3]  # world space
        half_height = math.tan(scene.camera.fov_y / 2)
        program = self._markers
        with _depth_tested():
            program.use()
            program.matrix("u_view_projection", _f32(projection @ view))
            for light in scene.lights:
                if light.name not in light_positions and light.position is None \
                        and light.orbit is None:
                    continue  # a directional light given by its direction is at infinity
                center = np.asarray(light_positions.get(light.name, light.world_position()))
                size = MARKER_SIZE * 2 * half_height * max(np.linalg.norm(center - eye), 1e-6)
                program.vec3("u_center", _f32(center))
                program.float("u_size", float(size))
                program.vec3("u_color", _f32(marker_color(light.diffuse, light.enabled)))
                self._octahedron.draw()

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
        """Free the programs and the marker's buffers (in this context)."""
        self._markers.delete()
        self._normals.delete()
        self._octahedron.delete()


def _f32(values: object) -> np.ndarray:
    return np.ascontiguousarray(values, dtype=np.float32)


class _depth_tested(SavedState):  # noqa: N801 - used as a statement: `with _depth_tested():`
    """Depth test on (less-or-equal, so a segment at the surface shows) for the duration;
    the state as it was afterwards, the program and vertex array included."""

    def __enter__(self) -> _depth_tested:
        super().__enter__()
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LEQUAL)
        return self
