"""What the overlays draw, as numbers (numpy only, no GL: `eggscene.gl.overlays` draws it):
the markers' meshes, where each marker stands and which way it turns, the exercise's Fig. 2
(the arrows N, V, L and R at an explained point) and Fig. 5 (an orbit's sphere, radii and
angle arcs).

A marker's mesh is in marker space, in units of the marker's radius, pointing along +z;
`frame(direction)` turns it onto the world. Fig. 5's lines are arcs, each
(centre (3,) world space, radius (world units), x (3,) unit, y (3,) unit, start, sweep
(radians)): the points centre + radius (cos a x + sin a y) for a from start to start + sweep,
or, with a sweep of 0, the segment from the centre along x, radius long.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from eggscene.geometry.mesh import Mesh
from eggscene.scene import Light

MARKER_SIZE = 0.025  # marker radius as a fraction of the view's height at the light's depth
# In units of that radius: a spot's cone and a directional light's arrow, along +z.
CONE_LENGTH, CONE_RADIUS = 4.0, 1.6
ARROW_LENGTH, ARROW_SHAFT, ARROW_HEAD, ARROW_HEAD_LENGTH = 5.0, 0.35, 1.1, 1.8
OUTSIDE = 1.15  # a direction-only light's arrow ends this many scene radii from its centre
FIG2_N, FIG2_V = (1.0, 1.0, 1.0), (0.62, 0.62, 0.62)  # N white, V grey; L, R the light's
FIG2_LENGTH = 0.12  # Fig. 2's arrows: length as a fraction of the view's height at their depth
NORMAL_LENGTH = 0.04  # normal segment length as a fraction of the object's diagonal
MAX_NORMALS = 20_000  # more would be a solid brush; dense meshes show every k-th vertex
SPHERE_LATITUDES, SPHERE_MERIDIANS = 5, 8  # Fig. 5's wireframe sphere
ANGLE_ARC = 1.0  # the angle arcs' radius, as a fraction of the orbit's: on its sphere
ANGLE_LABEL = 1.1  # where the angles are written, as a fraction of the orbit's radius
SPHERE_DIM = 0.35  # the sphere's lines, as a fraction of the light's colour

SHADE_FLOOR = 0.4  # a cone's or an arrow's face seen edge-on, as a fraction of the colour

# The markers' program (`eggscene.gl.overlays` compiles it; the exported page as GLSL ES).
MAX_MARKERS = 32
"""Markers (or arrows) per instanced draw: a vec4, a mat3 (3 vectors) and a vec4 each, 160
uniform vectors, inside the 256 that every OpenGL 3.3 vertex stage (and WebGL2's) has."""

MARKER_VERTEX = """#version 330 core
// A marker or one of Fig. 2's arrows an instance: one draw for a run of the same shape.
#define MAX_MARKERS MAX_MARKERS_VALUE
layout(location = 0) in vec3 a_position;  // marker space, in marker radii: +z the light's way
uniform mat4 u_view_projection;          // world -> clip space
uniform vec4 u_center[MAX_MARKERS];      // xyz: world space; w: the size, world units
uniform mat3 u_frame[MAX_MARKERS];       // marker -> world rotation
uniform vec4 u_color[MAX_MARKERS];       // rgb: the colour; a: 0 flat, 1 shaded
out vec3 v_world;                        // world space
flat out vec4 v_color;
void main() {
    vec4 c = u_center[gl_InstanceID];
    v_world = c.xyz + c.w * (u_frame[gl_InstanceID] * a_position);
    gl_Position = u_view_projection * vec4(v_world, 1.0);
    v_color = u_color[gl_InstanceID];
}
""".replace("MAX_MARKERS_VALUE", str(MAX_MARKERS))
MARKER_FRAGMENT = """#version 330 core
// Flat in the light's colour; a cone or an arrow darkened where its faces turn away from the
// eye (by the face's own normal, from the derivatives), so that its shape reads.
in vec3 v_world;  // world space
flat in vec4 v_color;  // rgb: the colour; a (the shading): 0 flat (a point light), 1 shaded
uniform vec3 u_eye;       // world space
out vec4 color;
void main() {
    // Drawn as lines (the hidden part's outline) the derivatives span no face: no shading.
    vec3 n = cross(dFdx(v_world), dFdy(v_world));  // world space
    float facing = dot(n, n) > 0.0 ? abs(dot(normalize(n), normalize(u_eye - v_world))) : 1.0;
    color = vec4(v_color.rgb * mix(1.0, SHADE_FLOOR + (1.0 - SHADE_FLOOR) * facing, v_color.a),
                 1.0);
}
""".replace("SHADE_FLOOR", f"{SHADE_FLOOR:.3f}")
MARKER_UNIFORMS = ("u_view_projection", "u_center", "u_frame", "u_color", "u_eye")
"""The uniforms the marker program has: the window's `Overlays` and the page set them."""

INSET = 0.08  # a light out of the picture: its marker this far (of the half-width) inside

Arc = tuple[np.ndarray, float, np.ndarray, np.ndarray, float, float]
"""(centre, radius, x, y, start, sweep): see the module."""
Orbit = tuple[Sequence[float], float, float, float, tuple[float, ...]]
"""(centre (3,) world space, radius, azimuth, elevation (radians), colour) of Fig. 5."""


# --- the markers' meshes ---------------------------------------------------------------------


def octahedron() -> Mesh:
    """An octahedron of radius 1: small, cheap, reads as a point from any side. (No face
    culling, so the winding does not matter.)"""
    corners = np.array(
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)], dtype=np.float32
    )
    triangles = np.array(
        [(x, y, z) for x in (0, 1) for y in (2, 3) for z in (4, 5)], dtype=np.uint32
    )
    return Mesh(corners, corners.copy(), triangles, closed=True)


def solid(rings: list[tuple[float, float]], segments: int = 16) -> Mesh:
    """A solid of revolution around +z through `rings` of (z, radius), in order; a ring of
    radius 0 is a single point (an apex, or the centre that closes an end). No face culling,
    so the winding does not matter."""
    angles = np.linspace(0.0, 2 * math.pi, segments, endpoint=False)
    points: list[tuple[float, float, float]] = []
    indices: list[np.ndarray] = []  # per ring, (segments,) the vertex of each angle
    for z, radius in rings:
        if radius == 0:
            indices.append(np.full(segments, len(points)))
            points.append((0.0, 0.0, z))
        else:
            indices.append(len(points) + np.arange(segments))
            points += [(radius * math.cos(t), radius * math.sin(t), z) for t in angles]
    triangles = []
    for low, high in zip(indices, indices[1:], strict=False):
        nxt = np.roll(np.arange(segments), -1)
        quads = np.stack([low, low[nxt], high[nxt], high], axis=1)  # (S, 4)
        for t in np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]):
            if len(set(t.tolist())) == 3:  # an apex makes half the quads' triangles empty
                triangles.append(t)
    positions = np.array(points, dtype=np.float32)
    return Mesh(positions, positions.copy(), np.array(triangles, dtype=np.uint32), closed=True)


def merged(*meshes: Mesh) -> Mesh:
    """`meshes` as one, their triangles renumbered."""
    offsets = np.cumsum([0] + [m.vertex_count for m in meshes[:-1]])
    return Mesh(
        np.concatenate([m.positions for m in meshes]),
        np.concatenate([m.normals for m in meshes]),
        np.concatenate([m.triangles + np.uint32(o) for m, o in zip(meshes, offsets, strict=True)]),
    )


def spot_marker() -> Mesh:
    """The octahedron where the spot is, and a cone from it opening along +z, its base closed."""
    cone = solid([(0.0, 0.0), (CONE_LENGTH, CONE_RADIUS), (CONE_LENGTH, 0.0)])
    return merged(octahedron(), cone)


def arrow() -> Mesh:
    """A shaft from the origin along +z and a head whose tip is at z = `ARROW_LENGTH`."""
    neck = ARROW_LENGTH - ARROW_HEAD_LENGTH
    return solid([(0.0, 0.0), (0.0, ARROW_SHAFT), (neck, ARROW_SHAFT), (neck, ARROW_HEAD),
                  (ARROW_LENGTH, 0.0)], segments=12)  # fmt: skip


def thin_arrow() -> Mesh:
    """Fig. 2's arrow: a thin shaft from the origin along +z, its tip at z = `ARROW_LENGTH`."""
    neck = ARROW_LENGTH - 1.0
    return solid([(0.0, 0.0), (0.0, 0.12), (neck, 0.12), (neck, 0.4), (ARROW_LENGTH, 0.0)],
                 segments=10)  # fmt: skip


# --- where a marker stands -------------------------------------------------------------------


def frame(direction: np.ndarray) -> np.ndarray:
    """(3, 3) rotation, marker -> world space, whose third column is the unit `direction`."""
    # Plain floats, not np.cross: a dozen of these a frame while Fig. 2 shows, and numpy's
    # per-call overhead would be most of their cost.
    zx, zy, zz = (float(c) for c in direction)
    if abs(zy) < 0.9:  # x = (0, 1, 0) x z
        xx, xy, xz = zz, 0.0, -zx
    else:  # x = (1, 0, 0) x z
        xx, xy, xz = 0.0, -zz, zy
    length = math.sqrt(xx * xx + xy * xy + xz * xz)
    xx, xy, xz = xx / length, xy / length, xz / length
    yx, yy, yz = zy * xz - zz * xy, zz * xx - zx * xz, zx * xy - zy * xx  # z x x
    return np.array([[xx, yx, zx], [xy, yy, zy], [xz, yz, zz]])


def marker_scale(fov_y: float) -> float:
    """A marker's radius per unit of its distance to the eye: `MARKER_SIZE` of the view's
    height at any depth."""
    return MARKER_SIZE * 2 * math.tan(fov_y / 2)


def placement(
    light: Light,
    dragged: np.ndarray | None,
    eye: np.ndarray,
    scale: float,
    sphere: Callable[[], tuple[np.ndarray, float]],
) -> tuple[np.ndarray, np.ndarray, float]:
    """(centre (3,) world space, frame (3, 3), size in world units) of `light`'s marker: at
    the light, or at `dragged` (world space) while it is dragged, `scale` (`marker_scale`)
    times its distance to `eye` large. A directional light given by its direction only is
    at infinity: its arrow ends just outside the scene (`sphere()`, its bounding sphere's
    centre and radius), on the side the light comes from, and points in."""
    if light.type == "point":
        center = light.world_position() if dragged is None else np.asarray(dragged)
        return center, np.eye(3), scale * max(float(np.linalg.norm(center - eye)), 1e-6)
    direction = light.travel_direction(dragged)  # world space, unit
    if light.type == "directional" and light.orbit is None and dragged is None:
        middle, radius = sphere()
        tip = middle - direction * radius * OUTSIDE
        size = scale * max(float(np.linalg.norm(tip - eye)), 1e-6)
        return tip - direction * ARROW_LENGTH * size, frame(direction), size
    center = light.world_position() if dragged is None else np.asarray(dragged)
    size = scale * max(float(np.linalg.norm(center - eye)), 1e-6)
    return center, frame(direction), size


def in_view(center: np.ndarray, view: np.ndarray, projection: np.ndarray,
            inset: float = INSET) -> np.ndarray:
    """`center` (world space) if the camera sees it, else the point at its depth moved in,
    towards the middle of the view, to `inset` (of the half-width) inside the view's edge: a
    light out of the picture still shows its marker, at the edge on its side. Behind the
    camera, its depth is taken in front, mirrored."""
    eye_space = view @ np.append(np.asarray(center, dtype=np.float64), 1.0)
    x, y, z = eye_space[:3]
    depth = max(abs(z), 1e-6)  # distance in front of the eye; behind: mirrored in front
    reach = max(abs(projection[0, 0] * x), abs(projection[1, 1] * y)) / depth  # max |ndc|
    if z < 0 and reach <= 1 - inset:
        return np.asarray(center, dtype=np.float64)
    if reach == 0:  # straight behind the eye: at the top edge
        x, y, reach = 0.0, depth / projection[1, 1], 1.0
    k = (1 - inset) / reach
    moved = np.array([x * k, y * k, -depth, 1.0])
    return (np.linalg.inv(view) @ moved)[:3]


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


# --- Fig. 2 ----------------------------------------------------------------------------------


def fig2_arrows(sample: object, model: str) -> list[tuple[str, np.ndarray, tuple[float, ...]]]:
    """The exercise's Fig. 2 at an explained point (`cpu.explain.Sample`): (label, unit
    direction (3,) world space, colour) for N, V and per light L and R (H for blinn)."""
    arrows = [("N", np.asarray(sample.normal), FIG2_N), ("V", np.asarray(sample.view), FIG2_V)]
    second = "R" if model == "phong" else "H"
    for part in sample.lights:
        color = marker_color(part.light.diffuse, True)
        arrows.append((f"L {part.light.name}", np.asarray(part.to_light), color))
        pale = tuple(0.5 + 0.5 * c for c in color)  # R beside its L: the same hue, paler
        arrows.append((f"{second} {part.light.name}", np.asarray(part.reflected), pale))
    return [(label, d, c) for label, d, c in arrows if np.linalg.norm(d) > 0]


def fig2_length(point: np.ndarray, eye: np.ndarray, fov_y: float) -> float:
    """World length of Fig. 2's arrows at `point` (world space), seen from `eye`:
    `FIG2_LENGTH` of the view's height there, so that they read the same at any zoom."""
    return FIG2_LENGTH * 2 * math.tan(fov_y / 2) * max(float(np.linalg.norm(point - eye)), 1e-6)


# --- Fig. 5 ----------------------------------------------------------------------------------


def fig5_wireframe(center: Sequence[float], radius: float) -> list[Arc]:
    """The orbit's sphere as `SPHERE_LATITUDES` circles of latitude (their planes
    horizontal) and `SPHERE_MERIDIANS` meridians (through the vertical axis), full circles."""
    c = np.asarray(center, dtype=np.float64)
    x_axis, y_axis, z_axis = np.eye(3)
    arcs: list[Arc] = []
    for i in range(1, SPHERE_LATITUDES + 1):
        lat = math.pi * (i / (SPHERE_LATITUDES + 1) - 0.5)
        arcs.append((c + radius * math.sin(lat) * y_axis, radius * math.cos(lat), x_axis,
                     z_axis, 0.0, 2 * math.pi))  # fmt: skip
    for i in range(SPHERE_MERIDIANS):
        a = math.pi * i / SPHERE_MERIDIANS
        meridian = math.cos(a) * x_axis + math.sin(a) * z_axis
        arcs.append((c, radius, meridian, y_axis, 0.0, 2 * math.pi))
    return arcs


def fig5_angles(center: Sequence[float], radius: float, azimuth: float,
                elevation: float) -> list[Arc]:  # fmt: skip
    """Fig. 5's radii (to azimuth 0, to the light's foot in the horizontal plane, to the
    light) and its two angle arcs: the azimuth from +x towards +z on the equator, the
    elevation up the meridian from the foot to the light, on the sphere through the light so
    that the object at the centre does not swallow them."""
    c = np.asarray(center, dtype=np.float64)
    x_axis, y_axis, z_axis = np.eye(3)
    foot = math.cos(azimuth) * x_axis + math.sin(azimuth) * z_axis  # unit
    ray = math.cos(elevation) * foot + math.sin(elevation) * y_axis
    r = ANGLE_ARC * radius
    return [
        (c, radius, x_axis, z_axis, 0.0, 0.0),  # az = 0
        (c, radius * math.cos(elevation), foot, z_axis, 0.0, 0.0),
        (c, radius, ray, z_axis, 0.0, 0.0),
        (c, r, x_axis, z_axis, 0.0, azimuth),
        (c, r, foot, y_axis, 0.0, elevation),
    ]


def fig5_labels(center: object, radius: float, azimuth: float,
                elevation: float) -> list[tuple[str, np.ndarray]]:  # fmt: skip
    """Where Fig. 5's angles are written: (text, world point beside its arc's middle); the
    angles in degrees, as the HUD gives them (azimuth in [0, 360), elevation signed)."""
    c = np.asarray(center, dtype=np.float64)
    r = ANGLE_LABEL * radius
    mid = azimuth / 2
    at_az = c + r * np.array([math.cos(mid), 0.0, math.sin(mid)])
    e = elevation / 2
    at_el = c + r * np.array([math.cos(azimuth) * math.cos(e), math.sin(e),
                                     math.sin(azimuth) * math.cos(e)])  # fmt: skip
    az_deg = math.degrees(azimuth) % 360.0
    el_deg = math.degrees(elevation) % 360.0
    el_deg = el_deg - 360.0 if el_deg > 180.0 else el_deg
    return [(f"az {az_deg:.1f}\N{DEGREE SIGN}", at_az), (f"el {el_deg:.1f}\N{DEGREE SIGN}", at_el)]
