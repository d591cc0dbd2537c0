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

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from eggscene.geometry.mesh import NORMAL_MODES, Mesh, with_normal_mode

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
    return _evaluate(_position_into, u, v, _float_dtype(dtype, complex_ok=True))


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
    return _evaluate(_normal_into, u, v, _float_dtype(dtype))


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
        "analytic": `normal` at each vertex; the others as
        `eggscene.geometry.mesh.with_normal_mode`.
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
    # keep columns 0 .. N - 1 only, column N being the seam that welds to column 0. Every
    # array below is written once, in place, into its final home: at large N the build is
    # bound by memory traffic, so temporaries and concatenations would cost more than the
    # arithmetic.
    ring = (n - 2) * n // 2  # vertices in the rows of one half
    apex = 1 + ring
    vertex_count = 2 + 2 * ring
    positions = np.empty((vertex_count, 3), dtype=dtype)
    vertex_normals = np.empty((vertex_count, 3), dtype=dtype)
    sin, cos = _sincospi(steps[:n])
    poles_u = np.array([0.0, 0.5], dtype=dtype)
    for first, rows in ((1, steps[1:half]), (apex + 1, steps[half + 1 : n])):
        block = slice(first, first + ring)
        shape = (half - 1, n, 3)
        _position_into(rows[:, None], sin, cos, positions[block].reshape(shape))
        _normal_into(rows[:, None], sin, cos, vertex_normals[block].reshape(shape))
    positions[[0, apex]] = position(poles_u, 0, dtype)
    vertex_normals[[0, apex]] = normal(poles_u, 0, dtype)

    # index[i, j]: the welded vertex of grid sample (i / N, j / N)
    index = np.empty((n + 1, n + 1), dtype=np.uint32)
    index[0] = index[n] = 0
    index[half] = apex
    index[1:half, :n] = np.arange(1, apex, dtype=np.uint32).reshape(half - 1, n)
    index[half + 1 : n, :n] = np.arange(apex + 1, vertex_count, dtype=np.uint32).reshape(
        half - 1, n
    )
    index[:, n] = index[::-1, 0]  # (u, 1) is (1 - u, 0)

    # Two triangles per cell, (c00, b, c11) and (c00, c11, d). r_u x r_v points outward on
    # u < 1/2 and inward on u > 1/2, so the second half runs the other way round (b and d
    # swapped) to stay counter-clockwise seen from outside. A cell touching a pole has two
    # welded corners, so one of its triangles is degenerate: rows 0 and N - 1 keep only
    # their first triangle, rows N/2 - 1 and N/2 only their second.
    c00, c10, c11, c01 = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    triangles = np.empty((2 * n * n - 4 * n, 3), dtype=np.uint32)
    inner = (half - 2) * 2 * n  # the triangles of the rows between a pole's and the apex's
    ends = np.cumsum([0, n, inner, n, n, inner, n])
    part = [triangles[a:b] for a, b in zip(ends[:-1], ends[1:], strict=True)]
    _corners(part[0], c00[0], c10[0], c11[0])
    lower, upper = slice(1, half - 1), slice(half + 1, n - 1)
    _cells(part[1], c00[lower], c10[lower], c11[lower], c01[lower])
    _corners(part[2], c00[half - 1], c11[half - 1], c01[half - 1])
    _corners(part[3], c00[half], c11[half], c10[half])
    _cells(part[4], c00[upper], c01[upper], c11[upper], c10[upper])
    _corners(part[5], c00[n - 1], c01[n - 1], c11[n - 1])

    return with_normal_mode(Mesh(positions, vertex_normals, triangles, closed=True), normals)


def _corners(out: np.ndarray, *corners: np.ndarray) -> None:
    """Write one triangle per grid cell into `out` (..., 3), corner by corner."""
    for k, corner in enumerate(corners):
        out[..., k] = corner.reshape(out.shape[:-1])


def _cells(out: np.ndarray, c00: np.ndarray, b: np.ndarray, c11: np.ndarray, d: np.ndarray) -> None:
    """Write each cell's two triangles (c00, b, c11) and (c00, c11, d) into `out` (2 R C, 3)."""
    # Corner by corner: six strided passes with long inner loops. Adding a six-offset
    # pattern to c00 in one broadcast is twice as slow (numpy's inner loop would
    # be six long).
    pairs = out.reshape(*c00.shape, 2, 3)
    _corners(pairs[:, :, 0], c00, b, c11)
    _corners(pairs[:, :, 1], c00, c11, d)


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


def _evaluate(into: Callable, u: ArrayLike, v: ArrayLike, dtype: np.dtype) -> np.ndarray:
    """`into(u, sin(pi v), cos(pi v), out)` over the broadcast of `u` and `v`, in `dtype`."""
    u = np.asarray(u, dtype=dtype)
    v = np.asarray(v, dtype=dtype)
    sin, cos = _sincospi(v)
    out = np.empty(np.broadcast_shapes(u.shape, v.shape) + (3,), dtype=dtype)
    into(u, sin, cos, out)
    return out


def _position_into(u: np.ndarray, sin: np.ndarray, cos: np.ndarray, out: np.ndarray) -> None:
    """`position` at u and at the v whose sin(pi v) and cos(pi v) are given, into `out`."""
    m, s = _factors(u)
    radius = 45 * m * s * (1 - m)  # f(u), signed: negative on u < 1/2
    np.multiply(radius, cos, out=out[..., 0])
    out[..., 1] = 160 * m * m
    np.multiply(radius, sin, out=out[..., 2])


def _normal_into(u: np.ndarray, sin: np.ndarray, cos: np.ndarray, out: np.ndarray) -> None:
    """`normal` at u and at the v whose sin(pi v) and cos(pi v) are given, into `out`."""
    m, s = _factors(u)
    q = s * s
    radial = 512 * m * s  # -8/5 g'(u): zero only at the poles
    axial = 9 * (3 - q * (6 + 5 * q))  # 8/5 f'(u): -72 or 27 at the poles, where radial is 0
    # The length of (radial, axial) rather than of the 3-vector: cos^2 + sin^2 is 1 anyway,
    # and hypot neither overflows nor loses the tiny radial part near the poles.
    length = np.hypot(radial, axial)
    radial = radial / length
    np.multiply(radial, cos, out=out[..., 0])
    out[..., 1] = axial / length
    np.multiply(radial, sin, out=out[..., 2])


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
