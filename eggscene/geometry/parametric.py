"""Parametric surfaces from formulas: positions on the (u, v) grid, exact normals, a welded mesh.

`derived` normals differentiate the formulas symbolically (`expression.derivative`), so
N = r_u x r_v is exact to rounding, not a finite difference. Where it vanishes because a
grid row collapses to one point (a pole: r_v = 0 there), the normal is the limit along the
row's neighbours, r_u x r_uv (the second-order term of r_u x r_v, one derivative more).

The grid is welded where the surface closes on itself: rows or columns that collapse to one
point (poles), and the last column onto the first, straight or reversed (v periodic, or the
egg's (u, 1) = (1 - u, 0)), likewise the last row onto the first. The cells' winding follows
r_u x r_v, which may flip across a pole (it does on the egg); each band of cells between
collapsed rows (or columns) is flipped so that the bands agree along the edges they share,
and then all of them when the enclosed volume comes out negative: closed surfaces face out.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import DTypeLike

import eggscene.expression as ex
from eggscene.errors import BuildError
from eggscene.geometry.mesh import Mesh, with_normal_mode

if TYPE_CHECKING:
    from eggscene.scene.shapes.parametric import Parametric

WELD_TOLERANCE = 1e-9  # relative to the surface's extent: samples this close are one point


# Memory for the values alive at once while formulas are evaluated: the grid is evaluated in
# blocks of points small enough that the graph's widest moment (`Program.width` values of a
# block each, complex for the tools' complex step) fits.
EVALUATION_BYTES = 64 << 20
MIN_BLOCK = 4096  # points: below this numpy's per-call overhead dominates


@dataclass(frozen=True, eq=False)
class Surface:
    """A shape's formulas parsed; the derivatives `derived` normals need, made when first
    asked for (`normals: none` never differentiates)."""

    r: tuple[ex.Node, ex.Node, ex.Node]
    normal: tuple[ex.Node, ...]  # the given normal formulas, or ()

    @functools.cached_property
    def _memo(self) -> dict[str, dict]:
        # one memo per variable, shared by x, y, z and by r_uv = d(r_u)/dv with r_v
        return {"u": {}, "v": {}}

    @functools.cached_property
    def r_u(self) -> tuple[ex.Node, ex.Node, ex.Node]:
        return tuple(ex.derivative(t, "u", self._memo["u"]) for t in self.r)  # type: ignore[return-value]

    @functools.cached_property
    def r_v(self) -> tuple[ex.Node, ex.Node, ex.Node]:
        return tuple(ex.derivative(t, "v", self._memo["v"]) for t in self.r)  # type: ignore[return-value]

    @functools.cached_property
    def r_uv(self) -> tuple[ex.Node, ex.Node, ex.Node]:
        return tuple(ex.derivative(t, "v", self._memo["v"]) for t in self.r_u)  # type: ignore[return-value]


@functools.lru_cache(maxsize=64)
def surface(x: str, y: str, z: str, normal: tuple[str, ...] = ()) -> Surface:
    """The parsed formulas of a surface (ExpressionError if one is wrong)."""
    r = tuple(ex.parse(s) for s in (x, y, z))
    return Surface(r, tuple(ex.parse(s) for s in normal))  # type: ignore[arg-type]


def of(shape: Parametric) -> Surface:
    return surface(shape.x, shape.y, shape.z, shape.normal)


def parameters(shape: Parametric) -> tuple[np.ndarray, np.ndarray]:
    """The grid's u (nu + 1) and v (nv + 1) samples, float64, ends exact."""
    return samples(shape.u_range, shape.v_range, shape.grid)


def samples(
    u_range: tuple[float, float], v_range: tuple[float, float], grid: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """u (nu + 1) and v (nv + 1) samples of the ranges on a grid of (nu, nv) steps, float64,
    ends exact."""
    out = []
    for (low, high), n in zip((u_range, v_range), grid, strict=True):
        t = np.arange(n + 1) / n
        out.append(low + (high - low) * t)
        out[-1][-1] = high
    return out[0], out[1]


def vector(nodes: Sequence[ex.Node], u, v, backend: ex.Backend | None = None):  # noqa: ANN001, ANN201
    """The three formulas `nodes` at (u, v), stacked on a last axis of 3 (numpy backend), in
    blocks of points within EVALUATION_BYTES; with another `backend`, the list of values."""
    code = ex.program(nodes)
    if backend is not None:
        with np.errstate(all="ignore"):
            return ex.evaluate_all(code, u, v, backend)
    shape = np.broadcast_shapes(np.shape(u), np.shape(v))
    uf = np.broadcast_to(u, shape).reshape(-1)
    vf = np.broadcast_to(v, shape).reshape(-1)
    out: np.ndarray | None = None
    for block in blocks(len(uf), code.width):
        with np.errstate(all="ignore"):
            parts = ex.evaluate_all(code, uf[block], vf[block])
        n = block.stop - block.start
        values = np.stack([np.broadcast_to(p, (n,)) for p in parts], axis=-1)
        if out is None or out.dtype != np.result_type(out, values):
            out = np.empty((len(uf), len(nodes)), np.result_type(values)) if out is None else \
                out.astype(np.result_type(out, values))
        out[block] = values
    if out is None:
        out = np.empty((0, len(nodes)))
    return out.reshape(*shape, len(nodes))


def blocks(points: int, width: int, itemsize: int = 16) -> list[slice]:
    """Slices of `points` flat points, each small enough that `width` values a point of
    `itemsize` bytes fit in EVALUATION_BYTES."""
    size = max(MIN_BLOCK, EVALUATION_BYTES // (itemsize * max(width, 1)))
    return [slice(start, min(start + size, points)) for start in range(0, points, size)]


def position(shape: Parametric, u, v) -> np.ndarray:  # noqa: ANN001
    """(..., 3) float64 (or complex, for complex u, v), object space."""
    return vector(of(shape).r, u, v)


def cross(shape: Parametric, u, v) -> np.ndarray:  # noqa: ANN001
    """r_u x r_v at (u, v), (..., 3) float64, not normalised, orientation as parametrised."""
    s = of(shape)
    return np.cross(vector(s.r_u, u, v), vector(s.r_v, u, v))


def given_normal(shape: Parametric, u, v) -> np.ndarray:  # noqa: ANN001
    """The user's normal formulas at (u, v), normalised, zero left zero: (..., 3) float64."""
    n = vector(of(shape).normal, u, v)
    return _unit(n)


def _unit(n: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    with np.errstate(all="ignore"):
        return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)


@dataclass(frozen=True, eq=False)
class Grid:
    """A shape's grid welded and oriented, before normals: what `mesh` and the tools share.

    sample : (V,) flat grid index of each vertex's sample (row-major over (nu + 1, nv + 1))
    vertex : (nu + 1, nv + 1) the vertex of each grid sample
    triangles : (T, 3) uint32, counter-clockwise seen from the outside of a closed surface
    flip : (nu + 1, nv + 1) +-1, the orientation applied at each sample's band
    poles : (V,) bool, vertices of a collapsed row or column
    """

    u: np.ndarray
    v: np.ndarray
    positions: np.ndarray
    sample: np.ndarray
    vertex: np.ndarray
    triangles: np.ndarray
    flip: np.ndarray
    poles: np.ndarray
    pole_side: np.ndarray  # (V, 2): per pole vertex, (+-1 side in u, +-1 side in v); 0 none
    closed: bool


def grid(shape: Parametric) -> Grid:
    """Weld and orient `shape`'s grid (see the module docstring)."""
    u, v = parameters(shape)
    nu, nv = shape.grid
    p = position(shape, u[:, None], v[None, :])  # (nu + 1, nv + 1, 3)
    finite = np.isfinite(p).all()
    extent = float(np.ptp(p.reshape(-1, 3), axis=0).max()) if finite else 1.0
    tol = WELD_TOLERANCE * max(extent, 1e-300)
    flat = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    pairs: list[tuple[np.ndarray, np.ndarray]] = []

    def close(a: np.ndarray, b: np.ndarray) -> np.ndarray:  # a component at a time: less memory
        out = np.abs(a[..., 0] - b[..., 0]) <= tol
        for k in (1, 2):
            out &= np.abs(a[..., k] - b[..., k]) <= tol
        return out

    rows = close(p, p[:, :1]).all(axis=1)  # collapsed rows: one point each
    cols = close(p, p[:1, :]).all(axis=0)
    for i in np.flatnonzero(rows):
        pairs.append((flat[i], np.full(nv + 1, flat[i, 0])))
    for j in np.flatnonzero(cols):
        pairs.append((flat[:, j], np.full(nu + 1, flat[0, j])))
    for last, first in ((flat[:, nv], flat[:, 0]), (flat[nu], flat[0])):
        a = p.reshape(-1, 3)[last]
        for candidate in (first, first[::-1]):
            if close(a, p.reshape(-1, 3)[candidate]).all():
                pairs.append((last, candidate))
                break
    parent = _union(flat.size, pairs)
    del flat, pairs
    # Each group's smallest index is its root (`_union`): the vertices are the roots in order,
    # numbered by a running count (np.unique's sort would cost seconds at 2048 x 2048).
    root = parent == np.arange(parent.size)
    canonical = np.flatnonzero(root)
    vertex = (np.cumsum(root, dtype=np.int64) - 1)[parent].astype(np.uint32)
    vertex = vertex.reshape(nu + 1, nv + 1)
    del parent, root

    # Bands of cells between collapsed rows / columns: one orientation each.
    row_band = np.cumsum(np.r_[0, rows[1:nu]])  # cell row i -> band (split after row i)
    col_band = np.cumsum(np.r_[0, cols[1:nv]])
    cell_band = row_band[:, None] * (col_band[-1] + 1) + col_band[None, :]  # (nu, nv)
    c00, c10, c11, c01 = vertex[:-1, :-1], vertex[1:, :-1], vertex[1:, 1:], vertex[:-1, 1:]
    cells = np.empty((nu, nv, 2, 3), dtype=np.uint32)  # filled in place: no stacked copies
    for t, corners in enumerate(((c00, c10, c11), (c00, c11, c01))):
        for k, c in enumerate(corners):
            cells[:, :, t, k] = c
    # Only edges at a welded or border vertex can be unpaired or cross a band: any other
    # edge joins two cells of one band, run in opposite directions by the grid's layout.
    special = np.bincount(vertex.reshape(-1), minlength=len(canonical)) > 1
    for edge in (vertex[0], vertex[-1], vertex[:, 0], vertex[:, -1]):
        special[edge] = True
    tri = cells.reshape(-1, 3)
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    if not keep.any():
        raise BuildError("the surface has no area: every cell of its grid collapses to a line "
                         "or a point", "x, y, z must together depend on both u and v")
    band = np.broadcast_to(cell_band[:, :, None], (nu, nv, 2)).reshape(-1)
    near = keep & special[tri].any(axis=1)
    band_flip = _orient_bands(tri[near], band[near], int(cell_band.max()) + 1, special)
    if (band_flip < 0).any():
        reverse = (band_flip[cell_band] < 0)
        cells[reverse] = cells[reverse][..., ::-1]
    tri = tri[keep]
    del cells, keep, band
    positions = p.reshape(-1, 3)[canonical]
    del p
    closed = _watertight(tri[special[tri].any(axis=1)], len(canonical), special)
    del special
    if closed and _signed_volume(positions, tri) < 0:
        tri, band_flip = tri[:, ::-1], -band_flip

    # Each sample's orientation: its cell band's (the last row / column use the cells before).
    sample_band = cell_band[np.minimum(np.arange(nu + 1), nu - 1)][:, np.minimum(
        np.arange(nv + 1), nv - 1)]
    flip = band_flip[sample_band]
    poles = np.zeros(len(canonical), dtype=bool)
    side = np.zeros((len(canonical), 2), dtype=np.int8)
    for i in np.flatnonzero(rows):
        k = vertex[i, 0]
        poles[k] = True
        side[k, 0] = 1 if i < nu else -1
    for j in np.flatnonzero(cols):
        k = vertex[0, j]
        poles[k] = True
        side[k, 1] = 1 if j < nv else -1
    return Grid(u, v, positions, canonical, vertex, np.ascontiguousarray(tri, np.uint32),
                flip, poles, side, closed)  # fmt: skip


def _union(size: int, pairs: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """Each index's smallest partner through the chains of `pairs` (vectorised union-find)."""
    parent = np.arange(size)
    if not pairs:
        return parent
    a = np.concatenate([x for x, _ in pairs])
    b = np.concatenate([y for _, y in pairs])
    while True:
        low = np.minimum(parent[a], parent[b])
        before = parent.copy()
        np.minimum.at(parent, a, low)
        np.minimum.at(parent, b, low)
        parent = parent[parent]
        if np.array_equal(parent, before):
            return parent


def _edges(tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each triangle's three directed edges (3T, 2) and the index of its triangle."""
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]).astype(np.int64)
    return e, np.tile(np.arange(len(tri)), 3)


def _orient_bands(tri: np.ndarray, band: np.ndarray, bands: int, special: np.ndarray
                  ) -> np.ndarray:  # fmt: skip
    """+-1 per band so that bands sharing an edge run it in opposite directions (`tri`: the
    triangles at a `special` vertex, where bands meet)."""
    flip = np.ones(bands, dtype=np.int64)
    if bands == 1 or len(tri) == 0:
        return flip
    e, t = _special_edges(tri, special)
    key = np.minimum(e[:, 0], e[:, 1]) * (int(e.max()) + 1) + np.maximum(e[:, 0], e[:, 1])
    order = np.argsort(key, kind="stable")
    k = key[order]
    same = np.flatnonzero(k[1:] == k[:-1])
    first, second = order[same], order[same + 1]
    b1, b2 = band[t[first]], band[t[second]]
    agree = e[first, 0] != e[second, 0]  # opposite directions: consistent as they are
    cross = b1 != b2
    links: dict[int, list[tuple[int, int]]] = {i: [] for i in range(bands)}
    for x, y, ok in zip(b1[cross], b2[cross], agree[cross], strict=True):
        links[int(x)].append((int(y), 1 if ok else -1))
        links[int(y)].append((int(x), 1 if ok else -1))
    seen = np.zeros(bands, dtype=bool)
    for start in range(bands):
        if seen[start]:
            continue
        seen[start], stack = True, [start]
        while stack:
            x = stack.pop()
            for y, rel in links[x]:
                if not seen[y]:
                    seen[y], flip[y] = True, flip[x] * rel
                    stack.append(y)
    return flip


def _special_edges(tri: np.ndarray, special: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`_edges` of `tri` that have a `special` end."""
    e, t = _edges(tri)
    at = special[e[:, 0]] | special[e[:, 1]]
    return e[at], t[at]


def _watertight(tri: np.ndarray, vertices: int, special: np.ndarray) -> bool:
    """Every edge with a `special` end in exactly two triangles, in opposite directions
    (`tri`: the triangles at a special vertex, all that such an edge can be in)."""
    if len(tri) == 0:
        return False
    e, _ = _special_edges(tri, special)
    directed = np.sort(e[:, 0] * vertices + e[:, 1])
    if (directed[1:] == directed[:-1]).any():
        return False
    reverse = np.sort(e[:, 1] * vertices + e[:, 0])
    return bool(np.array_equal(directed, reverse))


def _signed_volume(p: np.ndarray, tri: np.ndarray) -> float:
    total = 0.0
    for block in blocks(len(tri), 12):  # a few arrays of (n, 3) at a time
        a, b, c = (p[tri[block, i]] for i in range(3))
        total += float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum())
    return total / 6


def derived_normals(shape: Parametric, g: Grid) -> np.ndarray:
    """(V, 3) float64 unit normals of `g`'s vertices: r_u x r_v oriented, limits at poles."""
    s = of(shape)
    nv1 = len(g.v)
    n = np.empty((len(g.sample), 3))
    bad = np.zeros(len(g.sample), dtype=bool)
    width = ex.program(s.r_u + s.r_v).width + 12  # and the few (n, 3) arrays made here
    for block in blocks(len(g.sample), width):  # the memory of a block, not of the mesh
        i, j = np.divmod(g.sample[block], nv1)
        u, v = g.u[i], g.v[j]
        # an infinite derivative (asin(u) at u = 1) makes inf * 0 = NaN here: such a point is
        # marked bad just below and gets its faces' normal, so numpy need not warn of it
        with np.errstate(over="ignore", invalid="ignore"):
            c = np.cross(vector(s.r_u, u, v), vector(s.r_v, u, v)) * g.flip[i, j][:, None]
            n[block] = _unit(c)
            bad[block] = ~np.isfinite(np.linalg.norm(c, axis=1))
    for k in np.flatnonzero(g.poles):
        n[k] = _pole_normal(shape, g, k)
    bad |= ~np.isfinite(n).all(axis=1) | ~n.any(axis=1)
    if bad.any():  # a singular point that is no pole: the oriented faces around it
        n[bad] = _unit(_face_sum(g.positions, g.triangles))[bad]
    return n


def _pole_normal(shape: Parametric, g: Grid, k: int) -> np.ndarray:
    """The limit normal at pole vertex k: r_u x r_uv (or r_uv x r_v) along its row (column)."""
    s = of(shape)
    rows, cols = np.nonzero(g.vertex == k)
    su, sv = g.pole_side[k]
    if su:  # a collapsed row: r_v = 0, and r_u x r_v ~ du r_u x r_uv beside it
        i = rows[0]
        u, v = np.full(len(g.v), g.u[i]), g.v
        d = np.cross(vector(s.r_u, u, v), vector(s.r_uv, u, v)) * su
        nb = min(i, len(g.u) - 2) if su > 0 else max(i - 1, 0)
        d = d * g.flip[nb, np.arange(len(g.v))][:, None]
    else:  # a collapsed column: r_u = 0, and r_u x r_v ~ dv r_uv x r_v beside it
        j = cols[0]
        u, v = g.u, np.full(len(g.u), g.v[j])
        d = np.cross(vector(s.r_uv, u, v), vector(s.r_v, u, v)) * sv
        nb = min(j, len(g.v) - 2) if sv > 0 else max(j - 1, 0)
        d = d * g.flip[np.arange(len(g.u)), nb][:, None]
    d = _unit(d[np.isfinite(d).all(axis=1)])
    mean = d.sum(axis=0) if len(d) else np.zeros(3)
    faces = _face_sum(g.positions, g.triangles, only=k)
    if not np.isfinite(mean).all() or np.linalg.norm(mean) < 1e-12 * max(len(d), 1):
        mean = faces  # no second-order term either: the faces around it
    elif np.dot(mean, faces) < 0:
        mean = -mean
    return _unit(mean)


def _face_sum(p: np.ndarray, tri: np.ndarray, only: int | None = None) -> np.ndarray:
    """Area-weighted sum of the face normals at each vertex (or at vertex `only`)."""
    if only is not None:
        tri = tri[(tri == only).any(axis=1)]
    a, b, c = (p[tri[:, i].astype(np.int64)] for i in range(3))
    f = np.cross(b - a, c - a)
    if only is not None:
        return f.sum(axis=0)
    out = np.zeros_like(p)
    for i in range(3):
        np.add.at(out, tri[:, i].astype(np.int64), f)
    return out


def mesh(shape: Parametric, dtype: DTypeLike = np.float32) -> Mesh:
    """`shape` as a welded mesh, positions and normals computed in float64, stored in `dtype`."""
    g = grid(shape)
    positions = g.positions.astype(dtype)
    if shape.normals == "given":
        nv1 = len(g.v)
        i, j = np.divmod(g.sample, nv1)
        normals = given_normal(shape, g.u[i], g.v[j]).astype(dtype)
    elif shape.normals == "derived":
        normals = derived_normals(shape, g).astype(dtype)
    else:  # none, faceted: replaced below, never computed (nor the derivatives)
        normals = np.broadcast_to(np.zeros(1, dtype), positions.shape)
    base = Mesh(positions, normals, g.triangles, g.closed)
    mode = shape.normals if shape.normals in ("faceted", "none") else "analytic"
    return with_normal_mode(base, mode)


@dataclass(frozen=True)
class Unbounded:
    """A formula not finite (or beyond the limit) somewhere on its grid: `key` (and `item`,
    its index in a list of formulas such as `normal`; None for one), the part's characters
    `offset`..`end` in the source and what it is there."""

    key: str
    item: int | None
    offset: int
    message: str


def nonfinite(values: Mapping[str, object], keys: Sequence[str], limit: float = np.inf
              ) -> list[Unbounded]:  # fmt: skip
    """Each formula among `keys` of a parametric table's `values` that is not finite, or
    beyond +-`limit`, somewhere on its grid: the innermost part that stops being finite (or
    the formula itself, when it is finite but too large), and the first (u, v) where it
    does. Evaluated in blocks of grid rows, so that memory stays within EVALUATION_BYTES."""
    u, v = samples(values["u_range"], values["v_range"], values["grid"])  # type: ignore[arg-type]
    out = []
    for key in keys:
        sources = values[key]
        sources = sources if isinstance(sources, tuple) else (sources,)
        for n, source in enumerate(sources):
            node = ex.parse(source)
            found = _first_unbounded(node, u, v, limit)
            if found is None:
                continue
            part, (i, j), value = found
            text = source[part.offset : part.end] if part.end else source
            text = text if len(text) <= 40 else text[:37] + "..."
            beyond = "" if not np.isfinite(value) else f", beyond +-{limit:g}"
            message = f"{text} is {value:g}{beyond} at (u, v) = ({u[i]:.6g}, {v[j]:.6g})"
            out.append(Unbounded(key, n if len(sources) > 1 else None,
                                 part.offset if part.end else 0, message))  # fmt: skip
            break
    return out


def _first_unbounded(node: ex.Node, u: np.ndarray, v: np.ndarray, limit: float
                     ) -> tuple[ex.Node, tuple[int, int], float] | None:  # fmt: skip
    rows = max(1, blocks(len(u) * len(v), ex.program([node]).width)[0].stop // len(v))
    for start in range(0, len(u), rows):
        uu = u[start : start + rows, None]
        found = ex.first_nonfinite(node, uu, v[None, :], limit)
        if found is not None:
            part, index, value = found
            i, j = np.unravel_index(index, (len(uu), len(v)))
            return part, (start + int(i), int(j)), value
    return None
