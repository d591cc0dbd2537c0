"""GLUT's solid teapot, rebuilt from Newell's Bezier patches the way freeglut 3 draws it.

What freeglut 3's ``glutSolidTeapot(size)`` does, and this module reproduces:

1. **Frame.** Each control point (x, y, z) of `teapot_data` (Newell's frame, z up) becomes

       (X, Y, Z) = size / 2 * (x, z - 1.575, -y)

   i.e. old GLUT's ``glRotated(270, 1, 0, 0); glScaled(size/2, size/2, size/2);
   glTranslated(0, 0, -1.575)`` folded into the control points (old GLUT translated by 1.5;
   freeglut 3 uses 1.575, half the height, so the teapot is centred on the origin). The
   result is y up, spout towards +x, handle towards -x, in object space.
2. **32 patches.** Rim, body (2), lid (2) and bottom are drawn four times, turned about +y
   by 0, 90, 180 and 270 degrees ((X, Y, Z) -> (Z, Y, -X) per quarter turn); handle (2) and
   spout (2) twice, as they are and mirrored in Z (Z -> -Z) with the order of their rows
   reversed, which keeps them facing outward. Patch 4 p + k (p < 6, quarter turn k) and
   24 + 2 (p - 6) + m (p >= 6, m = 1 mirrored) is freeglut's order of input patch p.
3. **Tessellation.** `resolution` points per patch edge, at u, v = k / (resolution - 1)
   (freeglut's GLUT_SOLID_N_SUBDIV is 8); u runs along a patch's first control-point index,
   v along its second; freeglut's vertex normal is dP/dv x dP/du, which points outward.
   freeglut's triangles are wound clockwise seen from outside (GLUT documents that the
   teapot needs glFrontFace(GL_CW)); ours are the same triangles wound counter-clockwise.

Choices of ours:

- **Exact seams.** The Bernstein weights are evaluated from the pair (s, t) = (k, n-1-k)/(n-1)
  with formulas symmetric under s <-> t, and each cubic is summed as
  (w0 c0 + w3 c3) + (w1 c1 + w2 c2); where the four control values are equal the result is
  that value. So a patch edge is bit-identical to its neighbour's wherever the control points
  are, also where the neighbour runs the other way (the bottom meets the body with v
  reversed, a mirrored handle or spout half meets the other with u reversed).
- **Welding.** Vertices with bit-identical positions whose normals agree to `WELD_ANGLE` are
  merged into the first of them (freeglut's order), which keeps its normal (the others
  differ from it by rounding only). Every seam between patches is smooth (tangent-plane
  continuous), so every seam is welded; the one place where two unrelated vertices coincide,
  the handle's lower end on the body at (-1, -0.3375, 0) * size, keeps two vertices.
- **Apexes.** The bottom's u = 0 row is the centre of the base: its four control points
  coincide, so dP/dv = 0 along it. There the normal is the limit of dP/dv x dP/du / u as
  u -> 0, d2P/dudv x dP/du, which is exactly (0, -1, 0). The lid knob's u = 0 row is the
  top, but in freeglut's data two of its four control points sit 0.002 off the apex (an
  artefact of the archive freeglut took them from), so that row is a loop reaching
  0.00053 * size from the apex, on which dP/dv x dP/du is vertical but changes sign at
  v = 0.267 and 0.733 (freeglut overwrites the row's normals with (0, 1, 0) for this reason).
  We use d2P/dudv x dP/du there too: rows 0 and 1 of the net are level, so it is vertical,
  and it is outward, exactly (0, 1, 0); it is the limit of the normals at the corners
  u = 0, v = 0 or 1 from every direction. Off these two rows dP/dv x dP/du vanishes only
  inside the knob's fold (0 < u < 0.00058, see `evaluate`), where no mesh vertex lies;
  everywhere else the angle between dP/du and dP/dv stays above 26 degrees.
- **The knob's top is a fan.** The mesh moves the knob's apex row onto the apex (by at most
  0.00053 * size), welding it into one vertex. Kept as a loop, the part of it that runs
  backwards gives freeglut's strip 3 inverted slivers per quarter.
- **Dropped triangles.** Triangles of zero area (judged in `dtype`) are dropped: those with
  two corners on an apex and, at resolution 2 only, the spout tip's, whose corners lie on
  one line.
- **Precision.** Everything is computed in float64 and rounded to `dtype` at the end; positions
  are computed at size 1 and then multiplied by `size`, so they scale exactly linearly.

Counts for resolution n (derived in tests/test_geometry_teapot.py): 4 (n-1) (8n-7) + 2
vertices and 64 (n-1)^2 - 8 (n-1) triangles (4 fewer at n = 2); 1598 and 3080 for freeglut's
n = 8, against freeglut's unwelded 2048 and 3136.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from eggscene.geometry import teapot_data
from eggscene.geometry.mesh import NORMAL_MODES, Mesh, with_normal_mode

MIN_RESOLUTION = 2
MAX_RESOLUTION = 256
DEFAULT_RESOLUTION = 8
"""freeglut's GLUT_SOLID_N_SUBDIV: points per patch edge of glutSolidTeapot."""

PATCH_COUNT = 32

WELD_ANGLE = 1e-6
"""Radians: normals closer than this at a shared position are one vertex."""

# quarter turns about +y, (X, Y, Z) -> (Z, Y, -X) each, as freeglut's rotOrReflect
_QUARTER_TURNS = np.array(
    [
        [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        [[0, 0, 1], [0, 1, 0], [-1, 0, 0]],
        [[-1, 0, 0], [0, 1, 0], [0, 0, -1]],
        [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
    ],
    dtype=np.float64,
)
_MIRROR_Z = np.diag([1.0, 1.0, -1.0])


def _build_nets() -> tuple[np.ndarray, tuple[str, ...]]:
    """The 32 control nets at size 1 in glutSolidTeapot's frame, and each patch's part name."""
    x, y, z = teapot_data.CONTROL_POINTS.T
    # halving is exact, so these at size 1 times `size` later are freeglut's size / 2 scaling
    points = 0.5 * np.stack([x, z - teapot_data.Z_OFFSET, -y], axis=1)
    nets, names = [], []
    for p, indices in enumerate(teapot_data.PATCHES):
        net = points[indices].reshape(4, 4, 3)
        name = teapot_data.PATCH_NAMES[p]
        if p < teapot_data.ROTATED_PATCHES:
            nets += [net @ turn.T for turn in _QUARTER_TURNS]
            names += [name] * 4
        else:
            # reversing the rows undoes the mirror's flip of dP/dv x dP/du
            nets += [net, (net @ _MIRROR_Z)[::-1]]
            names += [name] * 2
    stacked = np.stack(nets) + 0.0  # + 0.0 turns -0.0 into 0.0
    stacked.flags.writeable = False
    return stacked, tuple(names)


CONTROL_NETS, PATCH_PARTS = _build_nets()
"""CONTROL_NETS: (32, 4, 4, 3) float64, object space at size 1; [patch, i (along u), j (along
v)]. Scale by `size` for glutSolidTeapot(size). PATCH_PARTS: the part each patch belongs to."""

KNOB_PATCHES = (12, 13, 14, 15)
"""The lid knob's four quarters; their u = 0 edge is the top of the teapot."""
BOTTOM_PATCHES = (20, 21, 22, 23)
"""The bottom's four quarters; their u = 0 edge is the centre of the base."""
APEX_PATCHES = KNOB_PATCHES + BOTTOM_PATCHES
"""Patches whose whole u = 0 edge is an apex: the lid knob's top, the centre of the base."""

DEGENERATE_CORNERS = tuple((p, 0.0, v) for p in APEX_PATCHES for v in (0.0, 1.0))
"""(patch, u, v) of the patch corners at an apex (the whole u = 0 edge of `APEX_PATCHES` is
one), where the normal is a limit: (0, 1, 0) on the knob, (0, -1, 0) on the bottom."""


_NETS_XYZ_FIRST = np.ascontiguousarray(np.moveaxis(CONTROL_NETS, -1, 0))
"""(3, 32, 4, 4): the nets with x, y, z first, so that the big arrays stay contiguous."""


def _weights(s: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """Cubic Bernstein weights at s, t = 1 - s; swapping s and t reverses them bit for bit."""
    return t * (t * t), 3 * (s * (t * t)), 3 * (t * (s * s)), s * (s * s)


def _cubic(w: tuple[np.ndarray, ...], c: tuple[np.ndarray, ...]) -> np.ndarray:
    """sum_k w_k c_k, summed symmetrically so that a reversed curve gives the same bits.

    Where the four values are equal the result is that value exactly (the weights need not
    sum to 1 exactly): a collapsed row of the net is one point, a level row keeps its height.
    """
    total = (w[0] * c[0] + w[3] * c[3]) + (w[1] * c[1] + w[2] * c[2])
    equal = (c[0] == c[1]) & (c[1] == c[2]) & (c[2] == c[3])
    if not equal.any():
        return total
    return np.where(equal, c[0], total)


def _cubic_derivative(s: np.ndarray, t: np.ndarray, c: tuple[np.ndarray, ...]) -> np.ndarray:
    """d/ds of sum_k w_k(s) c_k, from the hodograph: coinciding points give exactly 0."""
    return 3 * ((t * t) * (c[1] - c[0]) + (2 * (s * t)) * (c[2] - c[1]) + (s * s) * (c[3] - c[2]))


def _unit_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b normalised, for vectors along axis 0."""
    n = np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    length = np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    if not np.all(length > 0):
        raise ArithmeticError("teapot normal vanished; the apex handling missed a point")
    return n / length


def _check_size(size: float) -> float:
    size = float(size)
    if not (np.isfinite(size) and size > 0):
        raise ValueError(f"teapot size must be finite and > 0, got {size!r}")
    return size


def evaluate(
    patch: ArrayLike, u: ArrayLike, v: ArrayLike, size: float = 1.0, dtype: DTypeLike = np.float64
) -> tuple[np.ndarray, np.ndarray]:
    """Points and outward unit normals of teapot patches at arbitrary parameters.

    The normal is dP/dv x dP/du normalised; on the u = 0 edge of the `APEX_PATCHES` it is
    d2P/dudv x dP/du (see the module docstring). On the knob, for 0 < u < 0.00058, the exact
    normal points down over the middle of v: freeglut's data fold the surface there (the
    0.002 offset of two apex control points); no mesh vertex lies in that band (the first row
    after the apex is at u = 1/255 or more). Exactly on the fold's crease the normal is
    undefined and this raises ArithmeticError.

    Parameters
    ----------
    patch : array_like of int in [0, 32)
        Patch index, in freeglut's order (see `PATCH_PARTS`).
    u, v : array_like of float in [0, 1]
        Patch parameters; `patch`, `u` and `v` broadcast together to a shape S.
    size : float
        glutSolidTeapot's size, > 0.
    dtype : float64 (the default) or float32
        The arithmetic: the control nets, `u` and `v` are rounded to it and every step is
        computed in it, as a float32 evaluation on a GPU would be (the meshes are built in
        float64 and rounded, which is more exact).

    Returns
    -------
    positions : (*S, 3) of `dtype`, object space
    normals : (*S, 3) of `dtype`, object space, unit length, outward
    """
    size = _check_size(size)
    dtype = np.dtype(dtype)
    if dtype not in (np.float32, np.float64):
        raise ValueError(f"dtype must be float32 or float64, got {dtype}")
    patch, u, v = np.broadcast_arrays(
        np.asarray(patch, dtype=np.intp), np.asarray(u, dtype), np.asarray(v, dtype)
    )
    if np.any((patch < 0) | (patch >= PATCH_COUNT)):
        raise IndexError(f"patch index out of range [0, {PATCH_COUNT})")
    one = dtype.type(1)
    nets = np.moveaxis(CONTROL_NETS.astype(dtype, copy=False)[patch], -1, 0)  # (3, *S, 4, 4)
    by_column = tuple(nets[..., j] for j in range(4))  # (3, *S, 4 i) each
    sv, tv = v[..., None], one - v[..., None]
    rows = _cubic(_weights(sv, tv), by_column)  # (3, *S, 4): row i at v
    rows_v = _cubic_derivative(sv, tv, by_column)  # d/dv of each row
    su, tu = u, one - u
    wu = _weights(su, tu)
    rows, rows_v = tuple(rows[..., i] for i in range(4)), tuple(rows_v[..., i] for i in range(4))
    positions = _cubic(wu, rows)
    du = _cubic_derivative(su, tu, rows)
    dv = _cubic(wu, rows_v)
    apex = np.isin(patch, APEX_PATCHES) & (u == 0)
    if np.any(apex):
        dv = np.where(apex, _cubic_derivative(su, tu, rows_v), dv)
    normals = _unit_cross(dv, du)
    return np.moveaxis(positions, 0, -1) * dtype.type(size), np.moveaxis(normals, 0, -1)


def patch_points(resolution: int, size: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Every patch tessellated as freeglut does, before welding.

    Parameters
    ----------
    resolution : int in [2, 256]
        Points per patch edge, at u, v = k / (resolution - 1).
    size : float
        glutSolidTeapot's size, > 0.

    Returns
    -------
    positions : (32, n, n, 3) float64, object space; [patch, u index, v index]
    normals : (32, n, n, 3) float64, object space, unit length, outward
    """
    n = _check_resolution(resolution)
    size = _check_size(size)
    k = np.arange(n, dtype=np.float64)
    s, t = k / (n - 1), (n - 1 - k) / (n - 1)  # t is 1 - s, computed so that it mirrors s
    w = _weights(s, t)
    by_column = tuple(_NETS_XYZ_FIRST[..., j, None] for j in range(4))  # (3, 32, 4 i, 1)
    rows = _cubic(w, by_column)  # (3, 32, 4 i, n v)
    rows_v = _cubic_derivative(s, t, by_column)
    by_row = tuple(rows[:, :, i, None, :] for i in range(4))  # (3, 32, 1, n v)
    by_row_v = tuple(rows_v[:, :, i, None, :] for i in range(4))
    wu, su, tu = tuple(x[:, None] for x in w), s[:, None], t[:, None]  # (n u, 1)
    positions = _cubic(wu, by_row)  # (3, 32, n u, n v)
    du = _cubic_derivative(su, tu, by_row)
    dv = _cubic(wu, by_row_v)
    # an apex row's own tangent is (almost) zero: use its limit d2P/dudv there
    apex = list(APEX_PATCHES)
    dv[:, apex, 0] = _cubic_derivative(s[0], t[0], tuple(r[:, apex, 0] for r in by_row_v))
    normals = _unit_cross(dv, du)
    return (
        np.ascontiguousarray(np.moveaxis(positions, 0, -1)) * size,
        np.ascontiguousarray(np.moveaxis(normals, 0, -1)),
    )


def mesh(
    resolution: int = DEFAULT_RESOLUTION,
    size: float = 1.0,
    normals: str = "analytic",
    dtype: DTypeLike = np.float32,
) -> Mesh:
    """glutSolidTeapot(size) as a welded triangle mesh.

    Parameters
    ----------
    resolution : int in [2, 256]
        Points per Bezier patch edge; 8 is freeglut's.
    size : float
        glutSolidTeapot's size, > 0: the surface spans x in [-1.5, 1.71704] * size (a coarse
        mesh reaches a little less at the spout), y in [-0.7875, 0.7875] * size and
        z in [-1, 1] * size.
    normals : {"analytic", "none", "faceted"}
        "analytic": the patches' exact outward normals; the others as `with_normal_mode`.
    dtype : float32 or float64
        Of positions and normals.

    Returns
    -------
    Mesh
        positions (V, 3) and normals (V, 3) of `dtype`, object space; triangles (T, 3) uint32,
        counter-clockwise seen from outside, none of zero area.
    """
    if normals not in NORMAL_MODES:
        raise ValueError(f"unknown normals mode {normals!r}; expected one of {NORMAL_MODES}")
    dtype = np.dtype(dtype)
    if dtype.kind != "f":
        raise TypeError(f"teapot dtype must be a float type, got {dtype}")
    n = _check_resolution(resolution)
    points, point_normals = patch_points(n, size)
    # the knob's apex row is a loop within 0.00053 * size of the apex, which runs backwards
    # for part of its length: freeglut's strip there has inverted slivers, so make it a fan
    points[list(KNOB_PATCHES), 0] = CONTROL_NETS[KNOB_PATCHES[0], 0, 0] * size
    # zero area: two corners on a collapsed row, or, at resolution 2, the spout tip's corners
    # (all on one line); judged in `dtype`, the precision the renderer gets
    solid = _has_area(points.astype(dtype).astype(np.float64))
    points = points.reshape(-1, 3)
    point_normals = point_normals.reshape(-1, 3)
    keep, remap = _weld(points, point_normals, _edge_points(n))
    triangles = remap[_patch_triangles(n)[solid]].astype(np.uint32)
    built = Mesh(points[keep].astype(dtype), point_normals[keep].astype(dtype), triangles)
    return with_normal_mode(built, normals)


def _check_resolution(resolution: int) -> int:
    if isinstance(resolution, bool) or not isinstance(resolution, int | np.integer):
        raise TypeError(f"teapot resolution must be an int, got {resolution!r}")
    if not MIN_RESOLUTION <= resolution <= MAX_RESOLUTION:
        raise ValueError(
            f"teapot resolution must be in [{MIN_RESOLUTION}, {MAX_RESOLUTION}], got {resolution}"
        )
    return int(resolution)


def _edge_points(n: int) -> np.ndarray:
    """Indices into the unwelded (32, n, n) grid of the points on patch edges.

    Only these can coincide with another point: patch interiors do not meet (the handle and
    spout cut through the body, but not at grid points).
    """
    edge = np.ones((n, n), dtype=bool)
    edge[1:-1, 1:-1] = False
    return np.flatnonzero(np.broadcast_to(edge, (PATCH_COUNT, n, n)))


def _patch_triangles(n: int) -> np.ndarray:
    """(32 * 2 (n-1)^2, 3) indices into the unwelded (32, n, n) grid, counter-clockwise.

    freeglut's triangles (a, d, c) and (a, c, b) of each cell, with a = (u, v), b = (u, v+1),
    c = (u+1, v+1), d = (u+1, v), reversed: their normal (b - a) x (c - a) ~ dP/dv x dP/du.
    """
    grid = np.arange(PATCH_COUNT * n * n).reshape(PATCH_COUNT, n, n)
    a, b = grid[:, :-1, :-1], grid[:, :-1, 1:]
    c, d = grid[:, 1:, 1:], grid[:, 1:, :-1]
    cells = np.stack([np.stack([a, c, d], -1), np.stack([a, b, c], -1)], axis=-2)
    return cells.reshape(-1, 3)


def _has_area(grid: np.ndarray) -> np.ndarray:
    """(32 * 2 (n-1)^2,) whether each triangle of `_patch_triangles` has a nonzero area.

    `grid` is (32, n, n, 3); slicing it instead of gathering corners keeps this cheap.
    """
    a, b = grid[:, :-1, :-1], grid[:, :-1, 1:]
    c, d = grid[:, 1:, 1:], grid[:, 1:, :-1]
    ac, ad, ab = c - a, d - a, b - a

    def nonzero_cross(e: np.ndarray, f: np.ndarray) -> np.ndarray:
        return (
            (e[..., 1] * f[..., 2] != e[..., 2] * f[..., 1])
            | (e[..., 2] * f[..., 0] != e[..., 0] * f[..., 2])
            | (e[..., 0] * f[..., 1] != e[..., 1] * f[..., 0])
        )

    return np.stack([nonzero_cross(ac, ad), nonzero_cross(ab, ac)], axis=-1).ravel()


def _weld(
    points: np.ndarray, normals: np.ndarray, candidates: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Merge bit-identical positions whose normals agree to `WELD_ANGLE`.

    Parameters
    ----------
    points, normals : (N, 3) float64
    candidates : (C,) int, optional
        The only points that may coincide with others (default: all).

    Returns
    -------
    keep : (V,) indices of the points kept as vertices, in their original order
    remap : (N,) index of each point's vertex among the kept ones
    """
    owner = np.arange(len(points))
    pending = owner.copy() if candidates is None else np.asarray(candidates, dtype=np.intp)
    key = np.ascontiguousarray(points[pending] + 0.0)  # -0.0 == 0.0 must also match as bytes
    rows = key.view(np.dtype((np.void, key.dtype.itemsize * 3))).ravel()
    _, group = np.unique(rows, return_inverse=True)
    group = group.ravel()
    leader = np.empty(group.max() + 1, dtype=np.intp)
    cos_min = np.cos(WELD_ANGLE)
    # one pass per distinct normal at a position: the first pending point of each position
    # leads, and takes every pending point there whose normal agrees with its own
    while pending.size:
        _, first = np.unique(group, return_index=True)
        leader[group[first]] = pending[first]
        lead = leader[group]
        agree = np.einsum("ij,ij->i", normals[pending], normals[lead]) >= cos_min
        agree[first] = True  # a leader owns itself, whatever the rounding of its dot
        owner[pending[agree]] = lead[agree]
        pending, group = pending[~agree], group[~agree]
    # owners come first in their group, so owner[i] <= i and owners own themselves
    kept = owner == np.arange(len(points))
    return np.flatnonzero(kept), (np.cumsum(kept) - 1)[owner]
