"""The CPU lighting reference: the formula (`eggscene.cpu.formula`) on the renderer's meshes.

Pure numpy, no GL. `render` rasterises a scene (`eggscene.cpu.raster`) with the same meshes,
camera and shading mode as the GPU renderer and evaluates the formula at its pixels, and
`render_frame` also says which pixels are safe to compare (away from silhouettes). The
formula's own names (`shade`, `shade_terms`, `EyeLight`, `eye_lights`, ...) are importable
from here too.

With `lighting.two_sided` a back face (clockwise on screen, for a mirrored node
counter-clockwise, as the renderer's glFrontFace) is lit with -N and the node's back material.
Where the formula is evaluated depends on the shading mode, as in the GPU program: per fragment
(phong), per vertex and then interpolated (gouraud), or once per triangle, at its centroid with
its face normal, the colour filling the triangle (flat).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from eggscene.cpu import raster
from eggscene.cpu.formula import (
    TERMS,
    UNLIT,
    EyeLight,
    LightTerms,
    Terms,
    attenuation,
    encode,
    eye_lights,
    shade,
    shade_terms,
    spot_factor,
)
from eggscene.geometry import transform
from eggscene.geometry.mesh import Mesh
from eggscene.scene import Scene, Shape

__all__ = [
    "TERMS", "UNLIT", "Drawn", "EyeLight", "Frame", "LightTerms", "Terms", "attenuation",
    "coverage_mask", "draw", "eye_lights", "interior_mask", "render", "render_frame", "shade",
    "shade_terms", "spot_factor",
]


@dataclass(frozen=True, eq=False)
class Frame:
    """A rendered image and what each pixel shows; every array is top row first.

    Attributes
    ----------
    color : (H, W, 3) float64 RGB in [0, 1] (unclamped with ``render_frame(clamp=False)``);
        the background where nothing is drawn; encoded as `output.encoding` says when clamped
    covered : (H, W) bool, a triangle was drawn there
    interior : (H, W) bool, covered, its 3x3 neighbourhood covered by the same object, and
        no depth discontinuity (silhouette, self-occlusion) in that neighbourhood: the pixels a
        comparison with another rasteriser can trust
    item : (H, W) int64, index into ``scene.draw_items(time)`` of the object drawn, -1 if none
    triangle : (H, W) int64, triangle of that object's mesh, -1 if none
    depth_eye : (H, W) float64, distance along the view axis (-z eye), inf if none
    edge_distance : (H, W) float64, pixels from the centre to the nearest edge of its
        triangle (flat shading and faceted normals are discontinuous across edges), inf if
        none
    """

    color: np.ndarray
    covered: np.ndarray
    interior: np.ndarray
    item: np.ndarray
    triangle: np.ndarray
    depth_eye: np.ndarray
    edge_distance: np.ndarray


def render(
    scene: Scene,
    size: tuple[int, int] | None = None,
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
    mesh_dtype: type = np.float32,
    clamp: bool = True,
) -> np.ndarray:
    """The scene's image as the formula says it should look.

    Parameters
    ----------
    scene : the validated scene
    size : (width, height) in pixels; default ``scene.window.size``
    time : animation time in seconds (spinning nodes)
    meshes : meshes to use instead of building ``scene``'s shapes (tests)
    mesh_dtype : the dtype the shapes are built in; float32 by default so that the vertices
        are exactly those the GPU renderer uploads (the arithmetic is float64 regardless)
    clamp : clip each colour to [0, 1] (per vertex too, with gouraud); False gives the
        unclamped formula, as ``headless.render_float(clamp=False)`` draws it (but for
        gouraud vertex colours above 2^100: see `render_frame`)

    Returns
    -------
    (H, W, 3) float64 RGB, in [0, 1] when `clamp`, top row first
    """
    frame = render_frame(scene, size, time, meshes=meshes, mesh_dtype=mesh_dtype, clamp=clamp)
    return frame.color


def coverage_mask(
    scene: Scene,
    size: tuple[int, int] | None = None,
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(covered, interior): two (H, W) bool masks, top row first (see `Frame`)."""
    frame = render_frame(scene, size, time, meshes=meshes)
    return frame.covered, frame.interior


@dataclass(frozen=True, eq=False)
class Drawn:
    """What the rasteriser drew: the scene's meshes in eye space and the visible fragments,
    for `render_frame` and for explaining one pixel (`eggscene.cpu.explain`).

    Attributes
    ----------
    size : (width, height) in pixels
    view : (4, 4) world -> eye matrix
    lights : the enabled lights, eye space
    items : ``scene.draw_items(time)``
    positions : (V, 3) float64, every item's vertices concatenated, eye space
    normals : (V, 3) float64, their normals, eye space, not yet unit
    triangles : (T, 3) int64, into `positions`
    triangle_item : (T,) int64, the item each triangle belongs to
    offsets : (len(items) + 1,) first vertex of each item (and the total)
    triangle_offsets : (len(items) + 1,) first triangle of each item (and the total)
    fragments : the visible fragment of every covered pixel (window rows, bottom first)
    """

    size: tuple[int, int]
    view: np.ndarray
    lights: tuple[EyeLight, ...]
    items: tuple
    positions: np.ndarray
    normals: np.ndarray
    triangles: np.ndarray
    triangle_item: np.ndarray
    offsets: np.ndarray
    triangle_offsets: np.ndarray
    fragments: raster.Fragments

    def mirrored(self, index: int) -> bool:
        """Whether item `index`'s model-view mirrors (negative scale): the renderer then
        flips glFrontFace."""
        model_view = self.view @ self.items[index].model_matrix
        return bool(np.linalg.det(model_view[:3, :3]) < 0)

    def faces(self, triangles: np.ndarray, mirrored: bool) -> tuple[np.ndarray, np.ndarray]:
        """(face normals (K, 3) eye space, not unit; front (K,) bool) of these triangles.

        The face normal is that of the counter-clockwise winding in object space (a
        mirroring model-view reverses the winding in eye space). A triangle is front-facing
        when counter-clockwise on screen (for a mirrored node clockwise): under a
        perspective camera the sign of its eye-space normal towards the eye.
        """
        a, b, c = (self.positions[self.triangles[triangles, i]] for i in range(3))
        cross = np.cross(b - a, c - a)
        ccw = np.einsum("ij,ij->i", cross, -a) > 0
        return (-cross if mirrored else cross), ccw != mirrored

    def centroids(self, triangles: np.ndarray) -> np.ndarray:
        """(K, 3) eye space: where flat shading lights these triangles."""
        a, b, c = (self.positions[self.triangles[triangles, i]] for i in range(3))
        return (a + b + c) / 3


def draw(
    scene: Scene,
    size: tuple[int, int] | None = None,
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
    mesh_dtype: type = np.float32,
    window: tuple[int, int, int, int] | None = None,
    subpixel_bits: int | None = None,
) -> Drawn:
    """Build the scene's meshes (as the GPU renderer uploads them), move them into eye space
    and rasterise them (see `render_frame`); only the pixels of `window` (`raster.rasterize`)
    when given, with the vertices on a grid of 1 / 2^`subpixel_bits` pixels when given (a
    rasteriser's sub-pixel precision: `raster.rasterize`)."""
    width, height = size if size is not None else scene.window.size
    view = scene.camera.view_matrix()
    proj = scene.camera.projection_matrix(width / height)
    items = tuple(scene.draw_items(time))
    built: dict[Shape, Mesh] = dict(meshes or {})
    eye_pos, eye_nrm, tris, tri_item = [], [], [], []
    offsets, tri_offsets = [0], [0]  # first vertex / triangle of each object, concatenated
    for index, item in enumerate(items):
        shape = item.node.shape
        if shape not in built:
            from eggscene import geometry  # only when the scene's own shapes are needed

            built[shape] = geometry.build(shape, mesh_dtype)
        mesh = built[shape]
        model_view = view @ item.model_matrix
        p = mesh.positions.astype(np.float64)
        eye_pos.append(p @ model_view[:3, :3].T + model_view[:3, 3])
        eye_nrm.append(mesh.normals.astype(np.float64) @ transform.normal_matrix(model_view).T)
        tris.append(mesh.triangles.astype(np.int64) + offsets[-1])
        tri_item.append(np.full(mesh.triangle_count, index))
        offsets.append(offsets[-1] + mesh.vertex_count)
        tri_offsets.append(tri_offsets[-1] + mesh.triangle_count)

    if items:
        positions = np.concatenate(eye_pos)
        normals = np.concatenate(eye_nrm)
        triangles = np.concatenate(tris)
        triangle_item = np.concatenate(tri_item)
    else:
        positions, normals = np.zeros((0, 3)), np.zeros((0, 3))
        triangles, triangle_item = np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    clip = np.column_stack([positions, np.ones(len(positions))]) @ proj.T
    return Drawn(
        size=(width, height),
        view=view,
        lights=eye_lights(scene.lights, view, time=time),
        items=items,
        positions=positions,
        normals=normals,
        triangles=triangles,
        triangle_item=triangle_item,
        offsets=np.asarray(offsets),
        triangle_offsets=np.asarray(tri_offsets),
        fragments=raster.rasterize(clip, triangles, (width, height), window, subpixel_bits),
    )


def render_frame(
    scene: Scene,
    size: tuple[int, int] | None = None,
    time: float = 0.0,
    *,
    meshes: Mapping[Shape, Mesh] | None = None,
    mesh_dtype: type = np.float32,
    clamp: bool = True,
    drawn: Drawn | None = None,
) -> Frame:
    """Render `scene` and return the image with its coverage masks (see `render`); `drawn`
    is `draw`'s result for the same scene, size and time, when the caller has it already.

    With ``clamp=False`` the colours are left unclamped (per vertex too, with gouraud), as
    `headless.render_float` draws them with ``clamp=False``; ``color`` may then leave [0, 1].
    One difference: with gouraud the GPU caps each unclamped vertex colour at
    `shading.constants.GOURAUD_VERTEX_MAX` (2^100, 1.3e30) before interpolating
    (`lit_vertex.glsl`: an inf, or float32's largest beside a small colour, would interpolate
    to NaN) and this reference does not, so the two differ only where a vertex colour is
    above it.
    """
    lighting = scene.lighting
    if lighting.shading not in ("phong", "gouraud", "flat"):
        raise ValueError(f"unknown shading {lighting.shading!r}")
    if drawn is None:
        drawn = draw(scene, size, time, meshes=meshes, mesh_dtype=mesh_dtype)
    width, height = drawn.size
    lights = drawn.lights
    positions, normals, triangles = drawn.positions, drawn.normals, drawn.triangles
    offsets = drawn.offsets

    scale = scene.output.scale
    background = np.asarray(scene.window.background, dtype=np.float64)
    color = np.broadcast_to(background, (height * width, 3)).copy()
    item_img = np.full(height * width, -1, dtype=np.int64)
    tri_img = np.full(height * width, -1, dtype=np.int64)
    depth_img = np.full(height * width, np.inf)
    edge_img = np.full(height * width, np.inf)

    if drawn.items:
        frags = drawn.fragments
        corners = triangles[frags.triangle]  # (F, 3) vertex indices
        w = frags.weights[:, :, None]
        point = np.sum(w * positions[corners], axis=1)  # (F, 3) eye space
        frag_item = drawn.triangle_item[frags.triangle]
        for index, item in enumerate(drawn.items):
            sel = frag_item == index
            if not sel.any():
                continue
            front_material = item.node.material
            back_material = item.node.back_material or front_material
            mirrored = drawn.mirrored(index)

            def lit(points, normals_, front, _f=front_material, _b=back_material):
                """The colour at `points` of each side: the front's where `front`, else
                the back's (-N, the back material) with two_sided."""
                out = shade(points, normals_, _f, lights, lighting, clamp, scale)
                if lighting.two_sided and not np.all(front):
                    back = shade(points, -normals_, _b, lights, lighting, clamp, scale)
                    out = np.where(np.asarray(front)[:, None], out, back)
                return out

            frag_tri = frags.triangle[sel]
            if lighting.two_sided:
                front = drawn.faces(frag_tri, mirrored)[1]
            else:
                front = np.ones(len(frag_tri), dtype=bool)
            if lighting.shading == "gouraud":
                # Lit and clamped (unless `clamp` is off) per vertex, then interpolated, as
                # GL_SMOOTH does; with two_sided both sides' colours, the face choosing.
                lo, hi = offsets[index], offsets[index + 1]
                vertex_front = shade(
                    positions[lo:hi], normals[lo:hi], front_material, lights, lighting, clamp,
                    scale,
                )
                rgb = np.sum(w[sel] * vertex_front[corners[sel] - lo], axis=1)
                if lighting.two_sided and not np.all(front):
                    vertex_back = shade(positions[lo:hi], -normals[lo:hi], back_material,
                                        lights, lighting, clamp, scale)  # fmt: skip
                    back_rgb = np.sum(w[sel] * vertex_back[corners[sel] - lo], axis=1)
                    rgb = np.where(front[:, None], rgb, back_rgb)
            elif lighting.shading == "phong":
                normal = np.sum(w[sel] * normals[corners[sel]], axis=1)
                rgb = lit(point[sel], normal, front)
            else:
                # One colour per triangle: lit once, at the centroid with the face normal.
                faces, which = np.unique(frag_tri, return_inverse=True)
                face, face_front = drawn.faces(faces, mirrored)
                rgb = lit(drawn.centroids(faces), face, face_front)[which]
            color[frags.pixel[sel]] = rgb
        item_img[frags.pixel] = frag_item
        tri_img[frags.pixel] = frags.triangle - drawn.triangle_offsets[frag_item]
        depth_img[frags.pixel] = -point[:, 2]
        edge_img[frags.pixel] = frags.edge_distance

    def image(a: np.ndarray) -> np.ndarray:
        # Window rows count up from the bottom; images are stored top row first.
        return a.reshape(height, width, *a.shape[1:])[::-1].copy()

    item_2d, depth_2d = image(item_img), image(depth_img)
    footprint = 2 * np.tan(scene.camera.fov_y / 2) / height  # eye units per pixel per unit depth
    if clamp and scene.output.encoding == "srgb":
        color = encode(scene.output, color)  # the whole picture, background too, as the GPU
    return Frame(
        color=image(color),
        covered=item_2d >= 0,
        interior=interior_mask(item_2d, depth_2d, footprint),
        item=item_2d,
        triangle=image(tri_img),
        depth_eye=depth_2d,
        edge_distance=image(edge_img),
    )


def interior_mask(
    item: np.ndarray, depth: np.ndarray, footprint: float, tolerance: float = 1.0
) -> np.ndarray:
    """Pixels whose 3x3 neighbourhood shows one smooth piece of one object.

    Parameters
    ----------
    item : (H, W) int, object index per pixel, -1 where nothing is drawn
    depth : (H, W) float, distance along the view axis per pixel
    footprint : size of a pixel in eye units at unit depth
    tolerance : how many pixel footprints a second difference of depth may reach before the
        pixel counts as a depth discontinuity

    Returns
    -------
    (H, W) bool
    """
    h, w = item.shape
    pad_item = np.pad(item, 1, constant_values=-1)
    same = item >= 0
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            same &= pad_item[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w] == item

    # A smooth surface has depth nearly linear across pixels; a jump (an edge of the object
    # against itself, like the spout in front of the teapot's body) has a large second
    # difference along some direction through the pixel.
    z = np.where(np.isfinite(depth), depth, 0.0)
    pad_z = np.pad(z, 1, mode="edge")
    limit = tolerance * footprint * z
    jump = np.zeros((h, w), dtype=bool)
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        before = pad_z[1 - dy : 1 - dy + h, 1 - dx : 1 - dx + w]
        after = pad_z[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
        jump |= np.abs(before - 2 * z + after) > limit
    pad_jump = np.pad(jump, 1, constant_values=False)
    near_jump = np.zeros((h, w), dtype=bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            near_jump |= pad_jump[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
    return same & ~near_jump
