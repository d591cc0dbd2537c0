"""The exact references of `eggscene.normals.exact`, vectorised in long double.

mpmath at 50 digits costs about a millisecond a point: 17 000 points of a 128-step surface
took half a minute. numpy's long double (x86's 80-bit float, 64-bit significand, eps 1.1e-19)
evaluates the same formulas for the whole sample at once, 2048 times more finely than the
float64 normals being checked, so it serves as their reference wherever it is well
conditioned. Whether it is, is measured: the same formulas are evaluated in float64 too, and
where the two disagree by more than `AGREE` (float64's rounding there is large, so long
double's, 2048 times smaller, may approach a tolerance), or the tangents are (nearly)
parallel or vanish, as at a pole, whose reference is a limit, the point is `doubtful` and
`reference` hands it to mpmath. `eggscene.normals.check` has mpmath confirm the points whose
verdict is close too.

Where numpy has no wider float than float64 (some ARM builds), every point is doubtful and
the references are mpmath's alone, as slow as before but as exact.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from eggscene.normals.angles import Reference, angle_between, extended

AGREE = 1e-13
"""Radians the float64 and long double evaluations may differ by: long double's own error
is then about 1e-13 / 2048 = 5e-17, a tenth of the smallest tolerance (the egg's 8.9e-16),
so no verdict can turn on it. Measured on the seed scenes, off their poles: at most 4.7e-15
(the eggs), and 1.6e-13 at one teapot point, which mpmath then decides."""
DOUBTFUL_SINE = 1e-3
"""|r_u x r_v| below this fraction of |r_u| |r_v| (tangents within 0.06 degrees of
parallel, or a zero one): long double's rounding, divided by this sine, could approach the
float64 tolerance there, so mpmath decides."""

PI = np.longdouble("3.14159265358979323846264338327950288")  # pi to long double's digits

# The exercise's polynomials, ascending powers of u (as `eggscene.normals.exact` has them).
_EGG_F = (0, -45, 180, -270, 225, -90)
_EGG_G = (0, 0, 160, -320, 160)


def available() -> bool:
    """Whether numpy has a float wider than float64 here."""
    return extended() is not np.float64


def reference(
    normal: np.ndarray, doubtful: np.ndarray, exact_at: Callable[[np.ndarray], Reference]
) -> tuple[Reference, np.ndarray]:
    """The reference: `normal` ((N, 3) long double, unit, oriented) where it is sure, mpmath's
    (`exact_at(indices)`) at the `doubtful` points; and which points mpmath gave, (N,) bool."""
    if not available():
        doubtful = np.ones(len(normal), dtype=bool)
    hi = normal.astype(np.float64)
    lo = (normal - hi.astype(normal.dtype)).astype(np.float64)
    pole = np.zeros(len(normal), dtype=bool)
    index = np.flatnonzero(doubtful)
    if index.size:
        exact = exact_at(index)
        hi[index], lo[index], pole[index] = exact.hi, exact.lo, exact.pole
    return Reference(hi, lo, pole), doubtful.copy()


def _unit(n: np.ndarray, r_u: np.ndarray, r_v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """n / |n| and where it is doubtful (`DOUBTFUL_SINE`, or not finite)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        length = np.sqrt(np.sum(n * n, axis=-1))
        scale = np.sqrt(np.sum(r_u * r_u, axis=-1) * np.sum(r_v * r_v, axis=-1))
        doubtful = ~np.isfinite(length) | ~np.isfinite(scale) | ~(length > DOUBTFUL_SINE * scale)
        unit = n / np.where(doubtful, 1, length)[:, None]
    return np.where(doubtful[:, None], 0, unit), doubtful


def _as(x: ArrayLike, dtype: np.dtype) -> np.ndarray:
    """The parameters, float64 (as they were sampled), in `dtype`: exactly."""
    return np.asarray(x, dtype=np.float64).ravel().astype(dtype)


def _measured(
    evaluate: Callable[[np.dtype], tuple[np.ndarray, np.ndarray]],
) -> tuple[np.ndarray, np.ndarray]:
    """`evaluate(dtype)` -> (unit normals, degenerate) in long double, and doubtful: where it
    is degenerate in either precision, or float64 disagrees with it by more than `AGREE`."""
    wide, degenerate = evaluate(np.dtype(extended()))
    plain, degenerate_64 = evaluate(np.dtype(np.float64))
    with np.errstate(invalid="ignore"):
        apart = angle_between(wide.astype(np.float64), plain)
    return wide, degenerate | degenerate_64 | ~(apart <= AGREE)


def egg(u: ArrayLike, v: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The egg's outward unit normals at (u, v), long double, and which are doubtful (its
    poles u = 0, 1/2, 1)."""
    return _measured(lambda dtype: _egg(u, v, dtype))


def _egg(u: ArrayLike, v: ArrayLike, dtype: np.dtype) -> tuple[np.ndarray, np.ndarray]:
    u, v, pi = _as(u, dtype), _as(v, dtype), PI.astype(dtype)
    f, df = _polynomial(_EGG_F, u)
    g, dg = _polynomial(_EGG_G, u)
    c, s = np.cos(pi * v), np.sin(pi * v)
    r_u = np.stack([df * c, dg, df * s], axis=-1)
    r_v = np.stack([-pi * f * s, np.zeros_like(f), pi * f * c], axis=-1)
    n = np.cross(r_u, r_v)
    away = n[:, 0] * (f * c) + n[:, 2] * (f * s)  # outward: away from the axis
    n = np.where((away < 0)[:, None], -n, n)
    return _unit(n, r_u, r_v)


def _polynomial(coefficients: tuple[int, ...], u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    value, slope = np.zeros_like(u), np.zeros_like(u)
    for k in range(len(coefficients) - 1, -1, -1):  # Horner, value and derivative together
        slope = slope * u + value
        value = value * u + coefficients[k]
    return value, slope


def teapot(nets: np.ndarray, u: ArrayLike, v: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """dP/dv x dP/du of bicubic patches, unit, long double (`exact.exact_teapot`'s
    orientation); nets (N, 4, 4, 3) [i along u, j along v]."""
    return _measured(lambda dtype: _teapot(nets, u, v, dtype))


def _teapot(nets: np.ndarray, u: ArrayLike, v: ArrayLike,
            dtype: np.dtype) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    u, v = _as(u, dtype), _as(v, dtype)
    net = np.asarray(nets, dtype=np.float64).astype(dtype)
    bu, du = _bernstein(u)
    bv, dv = _bernstein(v)
    p_u = np.einsum("ni,nj,nijk->nk", du, bv, net)
    p_v = np.einsum("ni,nj,nijk->nk", bu, dv, net)
    return _unit(np.cross(p_v, p_u), p_v, p_u)


def _bernstein(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = 1 - s
    weights = np.stack([t**3, 3 * s * t**2, 3 * s**2 * t, s**3], axis=-1)
    slopes = np.stack([-3 * t**2, 3 * t**2 - 6 * s * t, 6 * s * t - 3 * s**2, 3 * s**2], axis=-1)
    return weights, slopes


def parametric(shape: object, u: ArrayLike, v: ArrayLike,
               cell_flip: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """r_u x r_v of a parametric shape from its symbolic derivatives, unit, long double, times
    the orientation of the grid cell each point is in (as `exact.exact_parametric`)."""
    return _measured(lambda dtype: _parametric(shape, u, v, cell_flip, dtype))


def _parametric(shape: object, u: ArrayLike, v: ArrayLike, cell_flip: np.ndarray,
                dtype: np.dtype) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    import eggscene.expression as ex
    from eggscene.geometry import parametric as surfaces

    u, v = _as(u, dtype), _as(v, dtype)
    s = surfaces.of(shape)
    backend = ex.numpy_backend()
    with np.errstate(all="ignore"):  # a formula's NaN or inf is a doubtful point, not a warning
        r_u = _vector(s.r_u, u, v, backend)
        r_v = _vector(s.r_v, u, v, backend)
        n = np.cross(r_u, r_v)
    (u0, u1), (v0, v1) = shape.u_range, shape.v_range
    nu, nv = shape.grid
    uf, vf = u.astype(np.float64), v.astype(np.float64)
    ci = np.clip(np.floor((uf - u0) / (u1 - u0) * nu), 0, nu - 1).astype(int)
    cj = np.clip(np.floor((vf - v0) / (v1 - v0) * nv), 0, nv - 1).astype(int)
    flip = np.asarray(cell_flip)[ci, cj].astype(dtype)
    return _unit(n * flip[:, None], r_u, r_v)


def _vector(nodes: object, u: np.ndarray, v: np.ndarray, backend: object) -> np.ndarray:
    """(N, 3) of three expression trees; a constant one broadcast to every point."""
    import eggscene.expression as ex

    return np.stack(
        [np.broadcast_to(np.asarray(ex.evaluate(t, u, v, backend), dtype=u.dtype), u.shape)
         for t in nodes], axis=-1)  # fmt: skip

