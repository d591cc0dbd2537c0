"""One pixel, term by term: the CPU reference's formula where the rasteriser put the pixel.

Pure numpy, no GL. `explain` rasterises the scene as `reference.render_frame` does
(`reference.draw`), finds the fragment a pixel shows and evaluates `formula.shade_terms`
there: with the same pixel centre, barycentric weights, normal, side and material, so that its
colour is exactly the reference's pixel (and within a level of the GPU's on interior pixels).
The terms are computed in eye space, as the shader does, and given in world space.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from eggscene.cpu import formula, raster, reference
from eggscene.geometry import transform
from eggscene.geometry.mesh import Mesh
from eggscene.scene import Light, Material, Scene, Shape


@dataclass(frozen=True, eq=False)
class LightPart(formula.LightTerms):
    """One light's terms (`formula.TERMS`) at one point: each (N, 3) array of `LightTerms`
    a (3,) vector, unit and world space, or an RGB colour; each (N,) a float.

    `distance` is None for a directional light (att is then 1); `reflected` is R (model
    phong) or H (blinn), `s` R.V or N.H, `specular_factor` max(S, 0)^n where N.L > 0.
    """

    light: Light


@dataclass(frozen=True, eq=False)
class Sample(formula.UnlitTerms):
    """The formula at one point: where it was evaluated, each light's terms, the sums.

    Attributes
    ----------
    point : (3,) world space
    normal : (3,) N as lit (unit; -N on a back face with two-sided lighting), world space
    view : (3,) V, unit, towards the eye, world space
    lights : one part per enabled light
    unclamped, clamped : (3,) the sum, before and after exposure (2^output.exposure) and the
        clamp to [0, 1]
    weight : the barycentric weight of this vertex (gouraud), else 1
    emission, global_ambient : (3,) ke and ka*Ga (`formula.UNLIT`)
    """

    point: np.ndarray
    normal: np.ndarray
    view: np.ndarray
    lights: tuple[LightPart, ...]
    unclamped: np.ndarray
    clamped: np.ndarray
    weight: float = 1.0


@dataclass(frozen=True, eq=False)
class PixelExplanation:
    """Why a pixel has its colour.

    Attributes
    ----------
    pixel : (x, y), image pixels, top-left origin
    size : (width, height) of the image
    object : the name of the node drawn there; None: the background
    background : (3,) the clear colour
    color : (3,) the pixel's colour in [0, 1], linear (the background where nothing is drawn)
    rgb8 : (3,) int, round(255 * encoded), what an 8-bit framebuffer stores
    encoded : (3,) `color` as `output.encoding` writes it (`color` itself under linear)
    front : a front face (False: a back face, lit with -N and the back material)
    interior : away from silhouettes and depth jumps (where rasterisers agree)
    edge_distance : pixels from the centre to its triangle's nearest edge
    material : the material used
    weights : (3,) the pixel's perspective-correct barycentric weights
    sample : where the formula was evaluated: the interpolated point and normal (phong),
        the centroid and the face normal (flat); with gouraud the vertices' terms
        interpolated with `weights` (``sample.clamped`` is then the interpolation of the
        clamped vertex colours, the pixel's colour)
    vertices : gouraud only: the three vertices' own samples, with their weights
    """

    pixel: tuple[int, int]
    size: tuple[int, int]
    object: str | None
    background: np.ndarray
    color: np.ndarray
    rgb8: np.ndarray
    front: bool = True
    interior: bool = False
    edge_distance: float = 0.0
    material: Material | None = None
    weights: np.ndarray | None = None
    sample: Sample | None = None
    vertices: tuple[Sample, ...] = ()
    encoded: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.encoded is None:
            object.__setattr__(self, "encoded", self.color)


def explain(
    scene: Scene, pixels: list[tuple[int, int]], size: tuple[int, int] | None = None,
    time: float = 0.0,
) -> list[PixelExplanation]:  # fmt: skip
    """Explain each of `pixels` ((x, y), top-left origin, inside the image) of the scene
    drawn at `size` (default the window's) and `time`. ValueError for a pixel outside.

    Only the pixels around them are rasterised (`window_around`), each exactly as in the
    whole frame, so one pixel costs a small part of a CPU frame."""
    drawn, interior = _drawn_around(scene, pixels, size, time)
    return [_explain_one(scene, drawn, interior, x, y) for x, y in pixels]


def _drawn_around(
    scene: Scene, pixels: list[tuple[int, int]], size: tuple[int, int] | None, time: float,
    meshes: Mapping[Shape, Mesh] | None = None,
) -> tuple[reference.Drawn, np.ndarray]:  # fmt: skip
    """The scene rasterised around `pixels` (ValueError for one outside the image) and its
    interior mask there: what `explain` and `pick` evaluate."""
    width, height = size if size is not None else scene.window.size
    for x, y in pixels:
        if not (0 <= x < width and 0 <= y < height):
            raise ValueError(f"pixel {x},{y} is outside the {width}x{height} image")
    window = window_around(pixels, (width, height))
    drawn = reference.draw(scene, (width, height), time, meshes=meshes, window=window)
    interior, _ = _interior(scene, drawn, window)
    return drawn, interior


INTERIOR_REACH = 2
"""How far (in pixels) the interior test at one pixel looks: its 3x3 neighbourhood's items,
and their depths' second differences, one pixel further (`reference.interior_mask`)."""


def window_around(
    pixels: list[tuple[int, int]], size: tuple[int, int]
) -> tuple[int, int, int, int]:
    """(x0, y0, x1, y1) in window coordinates (bottom row 0), for `raster.rasterize`: the
    box around `pixels` ((x, y), top-left origin) with INTERIOR_REACH + 1 pixels to spare, so
    that their fragments and interior tests are the whole frame's."""
    width, height = size
    margin = INTERIOR_REACH + 1
    xs = [x for x, _ in pixels] or [0]
    rows = [height - 1 - y for _, y in pixels] or [0]
    return (max(min(xs) - margin, 0), max(min(rows) - margin, 0),
            min(max(xs) + margin + 1, width), min(max(rows) + margin + 1, height))  # fmt: skip


def _interior(
    scene: Scene, drawn: reference.Drawn, window: tuple[int, int, int, int] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(interior (H, W) bool, item (H, W) int), top row first, as `render_frame` says; with
    a `window` (what `drawn` rasterised), computed inside it only (False outside), which is
    the whole frame's answer at least INTERIOR_REACH pixels inside its border."""
    width, height = drawn.size
    if window is None:
        window = (0, 0, width, height)
        whole = True
    else:
        whole = False
    # Arrays of the window only (rows counted from the bottom), not of the frame: at
    # 8192 x 8192 the frame's would be 1.2 GB for the 7 x 7 pixels around one explained.
    x0, y0, x1, y1 = window
    w, h = x1 - x0, y1 - y0
    frags = drawn.fragments
    item = np.full(w * h, -1, dtype=np.int64)
    depth = np.full(w * h, np.inf)
    if drawn.items:
        y, x = np.divmod(frags.pixel, width)
        inside = (x >= x0) & (x < x1) & (y >= y0) & (y < y1)
        local = (y[inside] - y0) * w + (x[inside] - x0)
        triangles = frags.triangle[inside]
        corners = drawn.triangles[triangles]
        point = np.sum(frags.weights[inside][:, :, None] * drawn.positions[corners], axis=1)
        item[local] = drawn.triangle_item[triangles]
        depth[local] = -point[:, 2]
    item_2d = item.reshape(h, w)[::-1]  # top row first
    depth_2d = depth.reshape(h, w)[::-1]
    footprint = 2 * np.tan(scene.camera.fov_y / 2) / height
    mask = reference.interior_mask(item_2d, depth_2d, footprint)
    if whole:
        return mask, item_2d
    return _InWindow(mask, window, height), item_2d


class _InWindow:
    """An interior mask computed in a window, indexed [y, x] as the frame's (top-left
    origin; False outside the window)."""

    def __init__(self, mask: np.ndarray, window: tuple[int, int, int, int], height: int
                 ) -> None:  # fmt: skip
        self.mask, self.window, self.height = mask, window, height

    def __getitem__(self, at: tuple[int, int]) -> bool:
        y, x = at
        x0, y0, x1, y1 = self.window
        row = y - (self.height - y1)  # the window's top row is the frame's height - y1
        if not (0 <= row < self.mask.shape[0] and x0 <= x < x1):
            return False
        return bool(self.mask[row, x - x0])


def _explain_one(
    scene: Scene, drawn: reference.Drawn, interior: np.ndarray, x: int, y: int
) -> PixelExplanation:
    width, height = drawn.size
    background = np.asarray(scene.window.background, dtype=np.float64)
    frags = drawn.fragments
    flat_index = (height - 1 - y) * width + x  # window rows count up from the bottom
    k = int(np.searchsorted(frags.pixel, flat_index))
    if k >= len(frags.pixel) or frags.pixel[k] != flat_index:
        encoded = formula.encode(scene.output, background)
        return PixelExplanation((x, y), (width, height), None, background, background,
                                _rgb8(encoded), encoded=encoded)  # fmt: skip

    lighting = scene.lighting
    triangle = int(frags.triangle[k])
    index = int(drawn.triangle_item[triangle])
    node = drawn.items[index].node
    mirrored = drawn.mirrored(index)
    tri = np.array([triangle])
    face, face_front = drawn.faces(tri, mirrored)
    front = bool(face_front[0]) or not lighting.two_sided
    material = node.material if front else (node.back_material or node.material)
    sign = 1.0 if front else -1.0
    corners = drawn.triangles[triangle]  # (3,) vertex indices
    weights = frags.weights[k]
    point = weights @ drawn.positions[corners]  # eye space
    lights = [li for li in scene.lights if li.enabled]
    scale = scene.output.scale

    def evaluate(points: np.ndarray, normals: np.ndarray) -> formula.Terms:
        return formula.shade_terms(points, sign * normals, material, drawn.lights, lighting)

    vertices: tuple[Sample, ...] = ()
    if lighting.shading == "gouraud":
        terms = evaluate(drawn.positions[corners], drawn.normals[corners])
        vertices = tuple(
            dataclasses.replace(_sample(terms, i, drawn.view, lights, scale),
                                weight=float(weights[i]))
            for i in range(3)
        )
        sample = _mix(vertices, point, weights @ drawn.normals[corners] * sign, drawn.view)
    elif lighting.shading == "phong":
        sample = _sample(evaluate(point[None], (weights @ drawn.normals[corners])[None]), 0,
                         drawn.view, lights, scale)  # fmt: skip
    else:
        sample = _sample(evaluate(drawn.centroids(tri), face), 0, drawn.view, lights, scale)
    encoded = formula.encode(scene.output, sample.clamped)
    return PixelExplanation(
        (x, y), (width, height), node.name, background, sample.clamped, _rgb8(encoded),
        encoded=encoded,
        front=front, interior=bool(interior[y, x]),
        edge_distance=float(frags.edge_distance[k]), material=material, weights=weights,
        sample=sample, vertices=vertices,
    )  # fmt: skip


def number(x: float) -> str:
    """A number as `eggscene explain`'s text and the window's panel write it (4 digits)."""
    return f"{x:.4g}"


def vector(a: object) -> str:
    """A vector or a colour as `number` writes each component: ``(0.1, 0.2, 0.3)``."""
    return "(" + ", ".join(number(float(v)) for v in np.asarray(a)) + ")"


def _rgb8(color: np.ndarray) -> np.ndarray:
    return np.round(np.clip(color, 0.0, 1.0) * 255).astype(int)


def _world(view: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rotation (3, 3), translation (3,)) of the eye -> world matrix."""
    inverse = np.linalg.inv(view)
    return inverse[:3, :3], inverse[:3, 3]


def _at(term: formula.Term, values: np.ndarray, i: int, rotation: np.ndarray) -> object:
    """Point `i` of a term's `values`, in world space: a vector moved by `rotation` (the
    eye -> world rotation), a float, or an RGB colour."""
    if term.kind == "vector":
        return rotation @ values[i]
    if term.kind == "scalar":
        return float(values[i])
    return np.array(values[i])


def _sample(terms: formula.Terms, i: int, view: np.ndarray, lights: list[Light],
            scale: float = 1.0) -> Sample:  # fmt: skip
    """Point `i` of `terms`, moved into world space; `scale` is 2^output.exposure."""
    rotation, translation = _world(view)
    parts = []
    for light, t in zip(lights, terms.lights, strict=True):
        values = {term.name: _at(term, getattr(t, term.name), i, rotation)
                  for term in formula.TERMS}  # fmt: skip
        if light.type == "directional":
            values["distance"] = None  # no distance: att is 1
        parts.append(LightPart(light=light, **values))
    return Sample(
        point=rotation @ terms.points[i] + translation,
        normal=rotation @ terms.normal[i],
        view=rotation @ terms.view[i],
        lights=tuple(parts),
        unclamped=np.array(terms.unclamped[i]),
        clamped=np.clip(terms.unclamped[i] * scale, 0.0, 1.0),
        **{term.name: _at(term, getattr(terms, term.name), i, rotation)
           for term in formula.UNLIT},
    )  # fmt: skip


def _blend(weights: list[float], values: list) -> object:
    """The weighted sum of the vertices' `values`; None when one is None; the value itself
    when all three are equal (not re-rounded by the sum)."""
    if any(value is None for value in values):
        return None
    first = np.asarray(values[0], dtype=np.float64)
    if all(np.array_equal(first, value) for value in values[1:]):
        return first
    pairs = zip(weights, values, strict=True)
    return sum(wi * np.asarray(value, dtype=np.float64) for wi, value in pairs)


def _blended(term: formula.Term, weights: list[float], values: list) -> object:
    """`_blend` of a term's values, a float for a scalar term."""
    value = _blend(weights, values)
    return float(value) if term.kind == "scalar" and value is not None else value


def _mix(vertices: tuple[Sample, ...], point_eye: np.ndarray, normal_eye: np.ndarray,
         view: np.ndarray) -> Sample:  # fmt: skip
    """Gouraud: the vertices' terms interpolated with their weights (what GL_SMOOTH does to
    the clamped colours); the point and normal are the pixel's own, for reference."""
    rotation, translation = _world(view)
    w = [v.weight for v in vertices]
    parts = []
    for j, first in enumerate(vertices[0].lights):
        per = [v.lights[j] for v in vertices]
        parts.append(LightPart(light=first.light, **{
            term.name: _blended(term, w, [getattr(p, term.name) for p in per])
            for term in formula.TERMS
        }))  # fmt: skip
    normal = rotation @ normal_eye
    length = np.linalg.norm(normal)
    return Sample(
        point=rotation @ point_eye + translation,
        normal=normal / length if length > 0 else normal,
        view=_blend(w, [v.view for v in vertices]),
        lights=tuple(parts),
        unclamped=_blend(w, [v.unclamped for v in vertices]),
        clamped=_blend(w, [v.clamped for v in vertices]),
        **{term.name: _blended(term, w, [getattr(v, term.name) for v in vertices])
           for term in formula.UNLIT},
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class Kept:
    """A picked surface point, kept so that it is explained again, alone, when a light or the
    camera moves (`explain_kept`): the object, its triangle and the pixel's weights.

    Attributes
    ----------
    item : index into ``scene.draw_items(time)``
    positions, normals : (3, 3) float64, the triangle's corners and vertex normals, object
        space (the float32 mesh's values, as the renderer uploads them)
    weights : (3,) the pick's perspective-correct barycentric weights
    pixel, size : where it was picked, (x, y) top-left origin, in an image of (width, height)
    interior, edge_distance : the pick's, for the text
    """

    item: int
    positions: np.ndarray
    normals: np.ndarray
    weights: np.ndarray
    pixel: tuple[int, int]
    size: tuple[int, int]
    interior: bool = False
    edge_distance: float = 0.0


def pick(
    scene: Scene, pixel: tuple[int, int], size: tuple[int, int] | None = None, time: float = 0.0
) -> tuple[PixelExplanation, Kept | None]:
    """`explain(scene, [pixel], size, time)` and what `explain_kept` needs to explain the same
    surface point again (None on the background)."""
    from eggscene import geometry

    shapes = {item.node.shape for item in scene.draw_items(time)}
    meshes = {shape: geometry.build(shape, np.float32) for shape in shapes}
    drawn, interior = _drawn_around(scene, [pixel], size, time, meshes)
    width, height = drawn.size
    x, y = pixel
    explanation = _explain_one(scene, drawn, interior, x, y)
    if explanation.object is None:
        return explanation, None
    frags = drawn.fragments
    k = int(np.searchsorted(frags.pixel, (height - 1 - y) * width + x))
    triangle = int(frags.triangle[k])
    index = int(drawn.triangle_item[triangle])
    mesh = meshes[drawn.items[index].node.shape]
    corners = mesh.triangles[triangle - int(drawn.triangle_offsets[index])].astype(np.int64)
    kept = Kept(index, mesh.positions[corners].astype(np.float64),
                mesh.normals[corners].astype(np.float64), np.array(frags.weights[k]),
                (x, y), (width, height), bool(interior[y, x]),
                float(frags.edge_distance[k]))  # fmt: skip
    return explanation, kept


def explain_kept(scene: Scene, kept: Kept, time: float = 0.0) -> PixelExplanation:
    """The kept point explained again in `scene` (its lights and camera moved, say): the
    same code as `explain` on a one-triangle, one-fragment draw, so the same formula; the
    cost of one point, not of rasterising the frame."""
    view = scene.camera.view_matrix()
    items = tuple(scene.draw_items(time))
    model_view = view @ items[kept.item].model_matrix
    positions = kept.positions @ model_view[:3, :3].T + model_view[:3, 3]  # eye space
    normals = kept.normals @ transform.normal_matrix(model_view).T  # eye space
    width, height = kept.size
    x, y = kept.pixel
    fragments = raster.Fragments(
        kept.size, np.array([(height - 1 - y) * width + x]), np.array([0]),
        kept.weights[None], np.zeros(1), np.array([kept.edge_distance]),
    )  # fmt: skip
    drawn = reference.Drawn(
        size=kept.size, view=view, lights=reference.eye_lights(scene.lights, view, time=time),
        items=items, positions=positions, normals=normals,
        triangles=np.array([[0, 1, 2]]), triangle_item=np.array([kept.item]),
        offsets=np.array([0, 3]), triangle_offsets=np.array([0, 1]), fragments=fragments,
    )  # fmt: skip
    return _explain_one(scene, drawn, _Constant(kept.interior), x, y)


class _Constant:
    """An (H, W) mask that is `value` everywhere, without the array."""

    def __init__(self, value: bool) -> None:
        self.value = value

    def __getitem__(self, index: object) -> bool:
        return self.value
