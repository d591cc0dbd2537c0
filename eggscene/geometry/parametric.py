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
from eggscene.geometry.mesh import Mesh, with_normal_mode

if TYPE_CHECKING:
    from eggscene.scene.shapes.parametric import Parametric

WELD_TOLERANCE = 1e-9  # relative to the surface's extent: samples this close are one point


@dataclass(frozen=True, eq=False)
class Surface:
    """A shape's formulas parsed, with the derivatives `derived` normals need."""

    r: tuple[ex.Node, ex.Node, ex.Node]
    r_u: tuple[ex.Node, ex.Node, ex.Node]
    r_v: tuple[ex.Node, ex.Node, ex.Node]
    r_uv: tuple[ex.Node, ex.Node, ex.Node]
    normal: tuple[ex.Node, ...]  # the given normal formulas, or ()


@functools.lru_cache(maxsize=64)
def surface(x: str, y: str, z: str, normal: tuple[str, ...] = ()) -> Surface:
    """The parsed formulas of a surface (ExpressionError if one is wrong)."""
    r = tuple(ex.parse(s) for s in (x, y, z))
    r_u = tuple(ex.derivative(t, "u") for t in r)
    r_v = tuple(ex.derivative(t, "v") for t in r)
    r_uv = tuple(ex.derivative(t, "v") for t in r_u)
    return Surface(r, r_u, r_v, r_uv, tuple(ex.parse(s) for s in normal))  # type: ignore[arg-type]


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
    """The three formulas `nodes` at (u, v), stacked on a last axis of 3 (numpy backend)."""
    with np.errstate(all="ignore"):
        parts = [ex.evaluate(n, u, v, backend) for n in nodes]
    if backend is not None:
        return parts
    shape = np.broadcast_shapes(np.shape(u), np.shape(v))
    return np.stack([np.broadcast_to(p, shape) for p in parts], axis=-1)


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

    def close(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.abs(a - b).max(axis=-1) <= tol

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
    canonical, vertex = np.unique(parent, return_inverse=True)
    vertex = vertex.reshape(nu + 1, nv + 1).astype(np.uint32)

    # Bands of cells between collapsed rows / columns: one orientation each.
    row_band = np.cumsum(np.r_[0, rows[1:nu]])  # cell row i -> band (split after row i)
    col_band = np.cumsum(np.r_[0, cols[1:nv]])
    cell_band = row_band[:, None] * (col_band[-1] + 1) + col_band[None, :]  # (nu, nv)
    c00, c10, c11, c01 = vertex[:-1, :-1], vertex[1:, :-1], vertex[1:, 1:], vertex[:-1, 1:]
    tri = np.stack([np.stack([c00, c10, c11], -1), np.stack([c00, c11, c01], -1)], 2)
    band = np.repeat(cell_band[:, :, None], 2, axis=2).reshape(-1)
    tri = tri.reshape(-1, 3)
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    tri, band = tri[keep], band[keep]
    band_flip = _orient_bands(tri, band, int(cell_band.max()) + 1)
    tri = np.where((band_flip[band] < 0)[:, None], tri[:, ::-1], tri)
    positions = p.reshape(-1, 3)[canonical]
    closed = _watertight(tri, len(canonical))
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


def _orient_bands(tri: np.ndarray, band: np.ndarray, bands: int) -> np.ndarray:
    """+-1 per band so that bands sharing an edge run it in opposite directions."""
    flip = np.ones(bands, dtype=np.int64)
    if bands == 1:
        return flip
    e, t = _edges(tri)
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


def _watertight(tri: np.ndarray, vertices: int) -> bool:
    """Every edge in exactly two triangles, in opposite directions."""
    if len(tri) == 0:
        return False
    e, _ = _edges(tri)
    directed = e[:, 0] * vertices + e[:, 1]
    reverse = e[:, 1] * vertices + e[:, 0]
    directed_sorted = np.sort(directed)
    if (directed_sorted[1:] == directed_sorted[:-1]).any():
        return False
    return bool(np.isin(reverse, directed_sorted).all())


def _signed_volume(p: np.ndarray, tri: np.ndarray) -> float:
    a, b, c = (p[tri[:, i]] for i in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def derived_normals(shape: Parametric, g: Grid) -> np.ndarray:
    """(V, 3) float64 unit normals of `g`'s vertices: r_u x r_v oriented, limits at poles."""
    s = of(shape)
    nv1 = len(g.v)
    i, j = np.divmod(g.sample, nv1)
    u, v = g.u[i], g.v[j]
    n = np.cross(vector(s.r_u, u, v), vector(s.r_v, u, v)) * g.flip[i, j][:, None]
    length = np.linalg.norm(n, axis=1)
    n = _unit(n)
    for k in np.flatnonzero(g.poles):
        n[k] = _pole_normal(shape, g, k)
    bad = ~np.isfinite(n).all(axis=1) | (np.linalg.norm(n, axis=1) == 0) | ~np.isfinite(length)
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
    if shape.normals == "given":
        nv1 = len(g.v)
        i, j = np.divmod(g.sample, nv1)
        normals = given_normal(shape, g.u[i], g.v[j])
    else:
        normals = derived_normals(shape, g)
    base = Mesh(g.positions.astype(dtype), normals.astype(dtype), g.triangles, g.closed)
    mode = shape.normals if shape.normals in ("faceted", "none") else "analytic"
    return with_normal_mode(base, mode)


def nonfinite(values: Mapping[str, object], keys: Sequence[str]) -> list[tuple[str, str]]:
    """(key, message) for each formula among `keys` of a parametric table's `values` that is
    not finite somewhere on its grid: the innermost part that stops being finite, and the
    first (u, v) where it does."""
    u, v = samples(values["u_range"], values["v_range"], values["grid"])  # type: ignore[arg-type]
    uu, vv = u[:, None], v[None, :]
    out = []
    for key in keys:
        sources = values[key]
        sources = sources if isinstance(sources, tuple) else (sources,)
        for n, source in enumerate(sources):
            found = ex.first_nonfinite(ex.parse(source), uu, vv)
            if found is None:
                continue
            node, index, value = found
            i, j = np.unravel_index(index, (len(u), len(v)))
            part = source[node.offset : node.end] if node.end else source
            part = part if len(part) <= 40 else part[:37] + "..."
            where = f"[{n}] " if len(sources) > 1 else ""
            out.append((key, f"{where}{part} is {value:g} at (u, v) = ({u[i]:.6g}, {v[j]:.6g})"))
            break
    return out
