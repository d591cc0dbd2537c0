"""The exercise's parametric egg: positions, exact outward normals and a welded mesh.

For 0 <= u, v <= 1 the exercise gives

    x = f(u) cos(pi v),   y = g(u),   z = f(u) sin(pi v)
    f(u) = -90u^5 + 225u^4 - 270u^3 + 180u^2 - 45u = 45 m s (1 - m)
    g(u) = 160u^4 - 320u^3 + 160u^2                 = 160 m^2

with m = u (1 - u) and s = 2u - 1. The factored forms keep full relative precision near the
roots u = 0, 1/2, 1, where the expanded polynomials cancel away their digits.

The exercise's normal is r_u x r_v = pi f(u) (g'(u) cos(pi v), -f'(u), g'(u) sin(pi v)).
The factor pi f(u) vanishes at the poles and is negative on u < 1/2, positive on u > 1/2,
while f g' = -14400 m^2 s^2 (1 - m) <= 0 says the bracket points inward everywhere. Dropping
the scalar and flipping the bracket gives the outward direction, scaled by 8/5 to integer
coefficients (exact in float32 too):

    n ~ (A cos(pi v), B, A sin(pi v)),   A = -8/5 g' = 512 m s,
                                         B =  8/5 f' = 9 (3 - 6q - 5q^2),   q = s^2

A = 0 only at the poles, where B = -72 (u = 0, 1) or 27 (u = 1/2), so the direction is finite
and nonzero on all of [0, 1]^2, and at the poles it is the limit normal (0, -1, 0) or (0, 1, 0).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from eggscene.mesh import NORMAL_MODES, Mesh, with_normal_mode

HEIGHT = 10.0
"""y of the apex u = 1/2; the bottom pole u = 0, 1 is at the origin."""

MIN_RESOLUTION = 4
MAX_RESOLUTION = 2048


def position(u: ArrayLike, v: ArrayLike, dtype: DTypeLike = np.float64) -> np.ndarray:
    """Points of the egg, computed in `dtype` throughout.

    Parameters
    ----------
    u, v : array_like, broadcastable, in [0, 1]
        Surface parameters; rounded to `dtype` first, as a GPU attribute would be.
    dtype : float32 or float64, or complex64 / complex128
        The complex types evaluate the same (analytic) formulas at complex parameters, for
        complex-step derivatives: Im position(u + ih, v) / h is dr/du to full precision.

    Returns
    -------
    (..., 3) array of `dtype`, object space; the broadcast shape of `u` and `v`, then xyz.
    """
    dtype = _float_dtype(dtype, complex_ok=True)
    u = np.asarray(u, dtype=dtype)
    v = np.asarray(v, dtype=dtype)
    m, s = _factors(u)
    radius = 45 * m * s * (1 - m)  # f(u), signed: negative on u < 1/2
    sin, cos = _sincospi(v)
    out = np.empty(np.broadcast_shapes(u.shape, v.shape) + (3,), dtype=dtype)
    out[..., 0] = radius * cos
    out[..., 1] = 160 * m * m
    out[..., 2] = radius * sin
    return out


def normal(u: ArrayLike, v: ArrayLike, dtype: DTypeLike = np.float64) -> np.ndarray:
    """Outward unit normals of the egg, exact at the poles, computed in `dtype` throughout.

    The direction of the exercise's r_u x r_v with the vanishing factor pi f(u) divided out
    and the orientation made outward (see the module docstring).

    Parameters
    ----------
    u, v : array_like, broadcastable, in [0, 1]
        Surface parameters; rounded to `dtype` first.
    dtype : float32 or float64

    Returns
    -------
    (..., 3) array of `dtype`, object space, unit length; (0, -1, 0) at u = 0 and u = 1,
    (0, 1, 0) at u = 1/2.
    """
    dtype = _float_dtype(dtype)
    u = np.asarray(u, dtype=dtype)
    v = np.asarray(v, dtype=dtype)
    m, s = _factors(u)
    q = s * s
    radial = 512 * m * s  # -8/5 g'(u): zero only at the poles
    axial = 9 * (3 - q * (6 + 5 * q))  # 8/5 f'(u): -72 or 27 at the poles, where radial is 0
    # The length of (radial, axial) rather than of the 3-vector: cos^2 + sin^2 is 1 anyway,
    # and hypot neither overflows nor loses the tiny radial part near the poles.
    length = np.hypot(radial, axial)
    radial = radial / length
    sin, cos = _sincospi(v)
    out = np.empty(np.broadcast_shapes(u.shape, v.shape) + (3,), dtype=dtype)
    out[..., 0] = radial * cos
    out[..., 1] = axial / length
    out[..., 2] = radial * sin
    return out


def mesh(resolution: int, normals: str = "analytic", dtype: DTypeLike = np.float32) -> Mesh:
    """The egg as a closed, welded triangle mesh.

    u and v are each cut into `resolution` equal steps. The grid's pole rows (u = 0 and 1,
    the bottom; u = 1/2, the apex) weld to one vertex each, and the seam welds sample
    (u, 1) to (1 - u, 0), the same point since f(1 - u) = -f(u) and g(1 - u) = g(u). Cells
    touching a pole become one triangle, every other cell two. The result is watertight
    (every edge in exactly two triangles, in opposite directions) with Euler characteristic 2.

    Parameters
    ----------
    resolution : int
        N, even, 4..2048 (even so that the apex u = 1/2 is a grid row).
    normals : {"analytic", "none", "faceted"}
        "analytic": `normal` at each vertex; the others as `eggscene.mesh.with_normal_mode`.
    dtype : float32 or float64
        Of positions and normals, which are also computed in it.

    Returns
    -------
    Mesh
        N^2 - 2N + 2 vertices and 2N^2 - 4N triangles (uint32), counter-clockwise seen from
        outside ("faceted" unwelds them into 3 vertices per triangle).

    Raises
    ------
    ValueError
        If `resolution` is not an even integer in 4..2048, `normals` is not a known mode or
        `dtype` is not float32 or float64.
    """
    n = _check_resolution(resolution)
    if normals not in NORMAL_MODES:
        raise ValueError(f"unknown normals mode {normals!r}; expected one of {NORMAL_MODES}")
    dtype = _float_dtype(dtype)
    half = n // 2
    steps = np.arange(n + 1, dtype=dtype) / dtype.type(n)  # u_i = v_i = i / N, rounded once

    # Vertex order: bottom pole, rows 1 .. N/2 - 1, apex, rows N/2 + 1 .. N - 1; the rings
    # keep columns 0 .. N - 1 only, column N being the seam that welds to column 0.
    rows = np.concatenate([np.arange(1, half), np.arange(half + 1, n)])
    u_rows, v_cols = steps[rows, None], steps[None, :n]
    ring = (n - 2) * n // 2  # vertices in the rows of one half
    poles_u = np.array([0.0, 0.5], dtype=dtype)
    positions = _assemble(position(u_rows, v_cols, dtype), position(poles_u, 0, dtype), ring)
    vertex_normals = _assemble(normal(u_rows, v_cols, dtype), normal(poles_u, 0, dtype), ring)

    # index[i, j]: the welded vertex of grid sample (i / N, j / N)
    index = np.empty((n + 1, n + 1), dtype=np.uint32)
    apex = 1 + ring
    index[0] = index[n] = 0
    index[half] = apex
    index[1:half, :n] = 1 + np.arange(ring, dtype=np.uint32).reshape(half - 1, n)
    index[half + 1 : n, :n] = apex + 1 + np.arange(ring, dtype=np.uint32).reshape(half - 1, n)
    index[:, n] = index[::-1, 0]  # (u, 1) is (1 - u, 0)

    # Two triangles per cell, (c00, b, c11) and (c00, c11, d). r_u x r_v points outward on
    # u < 1/2 and inward on u > 1/2, so the second half runs the other way round (b and d
    # swapped) to stay counter-clockwise seen from outside. Filled in place: this is most of
    # the build's time, and np.where / stack / boolean filtering cost four times as much.
    c00, c10, c11, c01 = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    cells = np.empty((n, n, 2, 3), dtype=np.uint32)
    lower, upper = slice(0, half), slice(half, n)
    cells[:, :, :, 0] = c00[:, :, None]
    cells[:, :, 0, 2] = c11
    cells[:, :, 1, 1] = c11
    cells[lower, :, 0, 1] = c10[lower]
    cells[lower, :, 1, 2] = c01[lower]
    cells[upper, :, 0, 1] = c01[upper]
    cells[upper, :, 1, 2] = c10[upper]
    # A cell touching a pole has two welded corners, so one of its triangles is degenerate:
    # rows 0 and N - 1 keep only their first triangle, rows N/2 - 1 and N/2 their second.
    triangles = np.concatenate(
        [
            cells[0, :, 0],
            cells[1 : half - 1].reshape(-1, 3),
            cells[half - 1, :, 1],
            cells[half, :, 1],
            cells[half + 1 : n - 1].reshape(-1, 3),
            cells[n - 1, :, 0],
        ]
    )

    return with_normal_mode(Mesh(positions, vertex_normals, triangles, closed=True), normals)


def _factors(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """m = u (1 - u) and s = 2u - 1, both to a few ulps relative, near the roots too."""
    # 1 - u and 2u - 1 are exact where they are small (Sterbenz), so no digits are lost.
    return u * (1 - u), 2 * u - 1


def _sincospi(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sin(pi v) and cos(pi v), in the dtype of `v`, exact zeros at half-integers.

    v is reduced exactly to t = v - k/2 with |t| <= 1/4 before multiplying by pi, so the
    results keep their relative precision where they are small (v near 0, 1/2, 1).
    """
    k = np.rint(2 * v.real)  # .real: complex v (complex step) is reduced by its real part
    t = v - k / 2  # exact: k / 2 is 0 or within a factor 2 of v (Sterbenz)
    theta = np.pi * t
    sin_t, cos_t = np.sin(theta), np.cos(theta)
    quarter = np.mod(k, 4)  # which quarter turn: sin(pi v) = s, c, -s, -c; cos = c, -s, -c, s
    odd = (quarter == 1) | (quarter == 3)
    sign = np.where(quarter >= 2, -1, 1).astype(v.dtype)
    # "+ 0" turns the -0.0 of an exact zero into 0.0.
    sin = sign * np.where(odd, cos_t, sin_t) + 0
    cos = sign * np.where(odd, -sin_t, cos_t) + 0
    return sin, cos


def _assemble(rings: np.ndarray, poles: np.ndarray, ring: int) -> np.ndarray:
    """(V, 3) vertex array: bottom pole, lower rings, apex, upper rings."""
    rings = rings.reshape(-1, 3)
    return np.concatenate([poles[:1], rings[:ring], poles[1:], rings[ring:]])


def _check_resolution(resolution: object) -> int:
    if (
        isinstance(resolution, bool)
        or not isinstance(resolution, int | np.integer)
        or not MIN_RESOLUTION <= resolution <= MAX_RESOLUTION
        or resolution % 2
    ):
        raise ValueError(
            f"egg resolution must be an even integer in {MIN_RESOLUTION}..{MAX_RESOLUTION}, "
            f"got {resolution!r}"
        )
    return int(resolution)


def _float_dtype(dtype: DTypeLike, complex_ok: bool = False) -> np.dtype:
    dtype = np.dtype(dtype)
    allowed = (np.float32, np.float64) + ((np.complex64, np.complex128) if complex_ok else ())
    if dtype not in allowed:
        names = "float32, float64, complex64 or complex128" if complex_ok else "float32 or float64"
        raise ValueError(f"dtype must be {names}, got {dtype}")
    return dtype
