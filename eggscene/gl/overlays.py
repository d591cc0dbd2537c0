"""What the app draws over the lit scene: light markers and normals as line segments (GL).

Both are unlit, drawn with the same view and projection as the scene and with depth test, so
a light behind the egg is hidden by it as it would be. They use small programs of their own
rather than the renderer's, which only knows how to light meshes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from pyglet import gl
from pyglet.graphics.shader import Shader, ShaderProgram

from eggscene import geometry
from eggscene.scene import Scene, Shape

MARKER_SIZE = 0.025  # marker radius as a fraction of the view's height at the light's depth
NORMAL_LENGTH = 0.04  # normal segment length as a fraction of the object's diagonal
MAX_NORMALS = 20_000  # more would be a solid brush; dense meshes show every k-th vertex

_MARKER_VERTEX = """#version 330 core
in vec3 position;
uniform mat4 u_view_projection;
uniform vec3 u_center;  // world space
uniform float u_size;
void main() { gl_Position = u_view_projection * vec4(u_center + u_size * position, 1.0); }
"""
_MARKER_FRAGMENT = """#version 330 core
uniform vec3 u_color;
out vec4 color;
void main() { color = vec4(u_color, 1.0); }
"""
_NORMAL_VERTEX = """#version 330 core
in vec3 position;  // object space
in vec3 normal;  // object space
in float end;  // 0 at the surface, 1 at the tip
uniform mat4 u_model;
uniform mat3 u_normal_world;
uniform mat4 u_view_projection;
uniform float u_length;  // world units
out vec3 v_color;
void main() {
    vec3 n = normalize(u_normal_world * normal);  // world space
    vec3 p = (u_model * vec4(position, 1.0)).xyz + end * u_length * n;
    v_color = 0.5 + 0.5 * n;
    gl_Position = u_view_projection * vec4(p, 1.0);
}
"""
_NORMAL_FRAGMENT = """#version 330 core
in vec3 v_color;
out vec4 color;
void main() { color = vec4(v_color, 1.0); }
"""

# An octahedron of radius 1: small, cheap, reads as a point from any side. (No face culling,
# so the winding does not matter.)
_OCTAHEDRON = np.array(
    [[(sx, 0, 0), (0, sy, 0), (0, 0, sz)] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)],
    dtype=np.float32,
).reshape(-1, 3)


def _mat(m: np.ndarray) -> tuple[float, ...]:
    """A row-major numpy matrix as the column-major sequence pyglet's uniforms take."""
    return tuple(float(v) for v in np.asarray(m, dtype=np.float64).T.reshape(-1))


def marker_color(diffuse: tuple[float, float, float], enabled: bool) -> tuple[float, ...]:
    """The light's own colour, so that the marker says which light it is; a light with no
    diffuse colour gets grey, a disabled one a third of its colour."""
    color = np.asarray(diffuse, dtype=np.float64)
    if color.max() <= 0:
        color = np.full(3, 0.5)
    color = np.clip(color / color.max(), 0, 1)
    return tuple(float(c) for c in (color if enabled else color / 3))


def normal_segments(positions: np.ndarray, normals: np.ndarray) -> dict[str, np.ndarray]:
    """Two vertices per normal (surface, tip), thinned to at most `MAX_NORMALS` normals."""
    step = max(1, math.ceil(len(positions) / MAX_NORMALS))
    p = np.repeat(positions[::step].astype(np.float32), 2, axis=0)
    n = np.repeat(normals[::step].astype(np.float32), 2, axis=0)
    end = np.tile(np.array([0.0, 1.0], dtype=np.float32), len(p) // 2)
    return {"position": p, "normal": n, "end": end}


class Overlays:
    """Light markers and normals for the scenes of one GL context."""

    def __init__(self) -> None:
        self._markers = ShaderProgram(
            Shader(_MARKER_VERTEX, "vertex"), Shader(_MARKER_FRAGMENT, "fragment")
        )
        self._normals = ShaderProgram(
            Shader(_NORMAL_VERTEX, "vertex"), Shader(_NORMAL_FRAGMENT, "fragment")
        )
        self._octahedron = self._markers.vertex_list(
            len(_OCTAHEDRON), gl.GL_TRIANGLES, position=("f", _OCTAHEDRON.reshape(-1))
        )
        self._normal_lists: dict[Shape, tuple[object, float]] = {}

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
            program["u_view_projection"] = _mat(projection @ view)
            for light in scene.lights:
                center = np.asarray(light_positions.get(light.name, light.world_position()))
                size = MARKER_SIZE * 2 * half_height * max(np.linalg.norm(center - eye), 1e-6)
                program["u_center"] = tuple(float(c) for c in center)
                program["u_size"] = float(size)
                program["u_color"] = marker_color(light.diffuse, light.enabled)
                self._octahedron.draw(gl.GL_TRIANGLES)
            program.stop()

    def draw_normals(
        self, scene: Scene, time: float, view: np.ndarray, projection: np.ndarray
    ) -> None:
        """Each vertex normal as a short segment, coloured by its world direction (n/2 + 1/2)."""
        program = self._normals
        with _depth_tested():
            program.use()
            program["u_view_projection"] = _mat(projection @ view)
            for item in scene.draw_items(time):
                vertex_list, diagonal = self._normal_list(item.node.shape)
                m3 = item.model_matrix[:3, :3]
                scale = abs(np.linalg.det(m3)) ** (1 / 3)
                if scale == 0:
                    continue
                program["u_model"] = _mat(item.model_matrix)
                program["u_normal_world"] = _mat(np.linalg.inv(m3).T)
                program["u_length"] = float(NORMAL_LENGTH * diagonal * scale)
                vertex_list.draw(gl.GL_LINES)
            program.stop()

    def _normal_list(self, shape: Shape) -> tuple[object, float]:
        """The shape's normal segments, built on first use and kept (shapes are few)."""
        if shape not in self._normal_lists:
            mesh = geometry.build(shape, np.float32)
            data = normal_segments(mesh.positions, mesh.normals)
            extent = mesh.positions.max(axis=0) - mesh.positions.min(axis=0)
            vertex_list = self._normals.vertex_list(
                len(data["end"]),
                gl.GL_LINES,
                position=("f", data["position"].reshape(-1)),
                normal=("f", data["normal"].reshape(-1)),
                end=("f", data["end"]),
            )
            self._normal_lists[shape] = (vertex_list, float(np.linalg.norm(extent)))
        return self._normal_lists[shape]

    def forget(self, scene: Scene) -> None:
        """Free the normals of shapes `scene` no longer draws (after a reload)."""
        for shape in self._normal_lists.keys() - scene.shapes():
            self._normal_lists.pop(shape)[0].delete()


class _depth_tested:  # noqa: N801 - used as a statement: `with _depth_tested():`
    """Depth test on (less-or-equal) for the duration; restores what was there."""

    def __enter__(self) -> None:
        self._depth = gl.glIsEnabled(gl.GL_DEPTH_TEST)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LEQUAL)

    def __exit__(self, *_: object) -> None:
        if not self._depth:
            gl.glDisable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LESS)
