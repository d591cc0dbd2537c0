"""Numerical normals and how to measure them: derivative estimators, exact references, angles.

Shared by `tools.normals` and the tests, so that both measure the same thing.

A surface is given by its positions alone, ``position(u, v, dtype) -> (..., 3)``; a normal
from positions is N = r_u x r_v from numerical partial derivatives, normalised. The
estimators (`METHODS`):

=============  =====================================================  ===========  =====
method         r_u (r_v alike)                                        evaluations  order
=============  =====================================================  ===========  =====
forward        (r(u + h) - r(u)) / h                                  3            1
central        (r(u + h) - r(u - h)) / 2h                             4            2
central4       (-r(u + 2h) + 8 r(u + h) - 8 r(u - h) + r(u - 2h)) / 12h  8         4
richardson     central at h, h/2, h/4, extrapolated twice             12           6
complex        Im r(u + ih) / h  (complex arithmetic, no cancellation)  2          2
=============  =====================================================  ===========  =====

The real stencils use the step that the arithmetic really takes, h' = fl(u + h) - u (the
classic trick: a step that is not a difference of two representable parameters would add an
error of its own of size eps u / h).

The exact references are evaluated with mpmath at 50 significant digits from the exercise's
formula (the egg: its expanded polynomials, independent of `eggscene.geometry.egg`'s factored
ones) or from the control points (the teapot's Bezier patches); where r_u x r_v vanishes (the
egg's poles, the teapot's collapsed rows) the reference is its limit, evaluated 1e-30 away.
Angles are atan2(|a x b|, a . b), which stays accurate near 0 where acos(a . b) does not; the
angle to a reference is computed in extended precision so that it resolves 1e-17.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

Position = Callable[[np.ndarray, np.ndarray, np.dtype], np.ndarray]
"""position(u, v, dtype) -> (..., 3) points of a surface, computed in `dtype`."""

EXACT_DIGITS = 50
POLE_OFFSET = "1e-30"
"""How far from a pole (in the parameter) the reference takes its limit normal."""

ANALYTIC_TOLERANCE_ULPS = 4
"""The analytic normals' stated accuracy: direction within 4 ulps of 1 radian of the exact
normal (tests/test_geometry_egg.py's ANGLE_ULPS), everywhere, poles included."""


@dataclass(frozen=True)
class Method:
    """A numerical derivative: its name, surface evaluations per normal, order in h."""

    name: str
    evaluations: int
    order: int
    complex_step: bool = False
    description: str = ""


METHODS: dict[str, Method] = {
    m.name: m
    for m in (
        Method("forward", 3, 1, description="(r(u+h) - r(u)) / h"),
        Method("central", 4, 2, description="(r(u+h) - r(u-h)) / 2h"),
        Method("central4", 8, 4, description="4th-order central stencil, +-h and +-2h"),
        Method("richardson", 12, 6, description="central at h, h/2, h/4, extrapolated twice"),
        Method("complex", 2, 2, complex_step=True, description="Im r(u + ih) / h"),
    )
}


def tolerance(dtype: DTypeLike) -> float:
    """Radians the analytic normals of `dtype` may be off by (`ANALYTIC_TOLERANCE_ULPS`)."""
    return ANALYTIC_TOLERANCE_ULPS * float(np.finfo(np.dtype(dtype)).eps)


def complex_dtype(dtype: DTypeLike) -> np.dtype:
    """complex64 for float32, complex128 for float64."""
    return np.result_type(np.dtype(dtype), np.complex64)


# ---------------------------------------------------------------------------- estimators


def _real_step(x: np.ndarray, h: float, dtype: np.dtype) -> np.ndarray:
    """The step the arithmetic really takes from `x` towards x + h, in `dtype`."""
    return (x + dtype.type(h)).astype(dtype) - x


def _central(
    position: Position,
    u: np.ndarray,
    v: np.ndarray,
    h: np.ndarray,
    axis: int,
    dtype: np.dtype,
    k: float = 1.0,
) -> np.ndarray:
    """(r(x + k h) - r(x - k h)) / (2 k h) along parameter `axis` (0: u, 1: v)."""
    step = (h * dtype.type(k))[..., None]
    hk = h * dtype.type(k)
    if axis == 0:
        plus, minus = position(u + hk, v, dtype), position(u - hk, v, dtype)
    else:
        plus, minus = position(u, v + hk, dtype), position(u, v - hk, dtype)
    return (plus - minus) / (2 * step)


def partials(
    position: Position,
    u: ArrayLike,
    v: ArrayLike,
    method: str,
    h: float,
    dtype: DTypeLike = np.float64,
) -> tuple[np.ndarray, np.ndarray]:
    """r_u and r_v of a surface at (u, v) by a numerical `method` with step `h`.

    Parameters
    ----------
    position : the surface, ``position(u, v, dtype)``; complex dtypes for "complex"
    u, v : (N,) parameters, rounded to `dtype` first
    method : a key of `METHODS`
    h : the nominal step, > 0
    dtype : float32 or float64, the arithmetic (complex64 / complex128 for "complex")

    Returns
    -------
    r_u, r_v : (N, 3) arrays of `dtype`; non-finite where the step vanished (h below the
        spacing of the floats at u).
    """
    dtype = np.dtype(dtype)
    u = np.asarray(u, dtype=dtype)
    v = np.asarray(v, dtype=dtype)
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {tuple(METHODS)}")
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if method == "complex":
            cdt = complex_dtype(dtype)
            ih = cdt.type(1j * h)
            r_u = position(u + ih, v.astype(cdt), cdt).imag / dtype.type(h)
            r_v = position(u.astype(cdt), v + ih, cdt).imag / dtype.type(h)
            return r_u.astype(dtype), r_v.astype(dtype)
        hu, hv = _real_step(u, h, dtype), _real_step(v, h, dtype)
        if method == "forward":
            base = position(u, v, dtype)
            r_u = (position(u + hu, v, dtype) - base) / hu[..., None]
            r_v = (position(u, v + hv, dtype) - base) / hv[..., None]
            return r_u, r_v
        out = []
        for axis, step in ((0, hu), (1, hv)):
            if method == "central":
                d = _central(position, u, v, step, axis, dtype)
            elif method == "central4":
                d1 = _central(position, u, v, step, axis, dtype)
                d2 = _central(position, u, v, step, axis, dtype, 2.0)
                d = (4 * d1 - d2) / 3
            else:  # richardson: D(h), D(h/2), D(h/4); errors h^2, h^4 cancelled in turn
                d_h, d_2, d_4 = (
                    _central(position, u, v, step, axis, dtype, k) for k in (1.0, 0.5, 0.25)
                )
                r_1, r_2 = (4 * d_2 - d_h) / 3, (4 * d_4 - d_2) / 3
                d = (16 * r_2 - r_1) / 15
            out.append(d)
        return out[0], out[1]


def normal_from_partials(r_u: np.ndarray, r_v: np.ndarray) -> np.ndarray:
    """(N, 3) r_u x r_v normalised, in the partials' dtype; zero where the cross product is
    zero (a pole: no direction), non-finite where a partial is."""
    n = np.cross(r_u, r_v)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        length = np.sqrt(np.sum(n * n, axis=-1, keepdims=True))
        return np.where(length > 0, n / np.where(length > 0, length, 1), 0).astype(r_u.dtype)


def numerical_normal(
    position: Position,
    u: ArrayLike,
    v: ArrayLike,
    method: str,
    h: float,
    dtype: DTypeLike = np.float64,
) -> np.ndarray:
    """Unit normals from positions alone: `partials` then `normal_from_partials`.

    The orientation is r_u x r_v's; positions alone do not say which side is out.
    """
    return normal_from_partials(*partials(position, u, v, method, h, dtype))


# ---------------------------------------------------------------------------- angles


def angle_between(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Angles in radians between the rows of `a` and `b` (..., 3): atan2(|a x b|, a . b).

    Accurate for small angles (acos(a . b) loses half the digits there) and for vectors of
    any length; 0 for a zero vector.
    """
    a, b = np.asarray(a), np.asarray(b)
    cross = np.cross(a, b)
    return np.arctan2(np.linalg.norm(cross, axis=-1), np.sum(a * b, axis=-1))


def _extended() -> type:
    """The widest float numpy has here: longdouble where it is wider than float64."""
    return np.longdouble if np.finfo(np.longdouble).eps < 1e-18 else np.float64


def angle_to_reference(estimate: ArrayLike, reference: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Angles between the rows of `estimate` (N, 3) and exact unit vectors.

    `reference` is the pair (hi, lo) of (N, 3) float64 arrays whose sum is the exact vector
    to about 1e-32 (`exact_egg` and `exact_teapot` return it). The angle is computed in
    extended precision (x86's 80-bit long double, 64-bit significand), so it resolves angles
    of 1e-17 between a float64 estimate and the reference; where numpy has no wider float
    it falls back to mpmath, row by row.

    Returns
    -------
    (N,) float64 radians; NaN where the estimate is not finite.
    """
    est = np.asarray(estimate, dtype=np.float64)
    hi, lo = reference
    wide = _extended()
    if wide is not np.float64:
        a = est.astype(wide)
        t = hi.astype(wide) + lo.astype(wide)
        return angle_between(a, t).astype(np.float64)
    import mpmath

    out = np.empty(len(est))
    with mpmath.workdps(30):
        for i, row in enumerate(est):
            if not np.all(np.isfinite(row)):
                out[i] = np.nan
                continue
            a = [mpmath.mpf(float(x)) for x in row]
            t = [
                mpmath.mpf(float(x)) + mpmath.mpf(float(y))
                for x, y in zip(hi[i], lo[i], strict=True)
            ]
            out[i] = float(mpmath.atan2(mpmath.norm(_cross(a, t)), mpmath.fdot(a, t)))
    return out


# ---------------------------------------------------------------------------- references


@dataclass(frozen=True, eq=False)
class Reference:
    """Exact outward unit normals at sample points, as (hi, lo) float64 pairs.

    Attributes
    ----------
    hi, lo : (N, 3) float64; hi + lo is the exact normal to ~1e-32
    pole : (N,) bool, r_u x r_v is exactly zero there (the reference is its limit); a normal
        from numerical partials has no direction at such a point
    """

    hi: np.ndarray
    lo: np.ndarray
    pole: np.ndarray

    @property
    def pair(self) -> tuple[np.ndarray, np.ndarray]:
        return self.hi, self.lo

    @property
    def nearest(self) -> np.ndarray:
        """(N, 3) float64, the reference rounded."""
        return self.hi


# The exercise's polynomials, ascending powers of u: f(u) = x / cos(pi v), g(u) = y.
_EGG_F = (0, -45, 180, -270, 225, -90)
_EGG_G = (0, 0, 160, -320, 160)


def _poly(coefficients: Sequence[int], u: object) -> tuple[object, object]:
    """The polynomial and its derivative at u (mpmath), ascending coefficients."""
    import mpmath

    value = mpmath.polyval(list(coefficients), u, asc=True)
    slope = mpmath.polyval([k * c for k, c in enumerate(coefficients)][1:], u, asc=True)
    return value, slope


def _cross(a: Sequence, b: Sequence) -> list:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _split(vectors: list[list]) -> Reference:
    """mpmath unit vectors -> (hi, lo) float64 pairs."""
    import mpmath

    hi = np.array([[float(x) for x in n] for n in vectors], dtype=np.float64).reshape(-1, 3)
    lo = np.array(
        [[float(x - mpmath.mpf(float(x))) for x in n] for n in vectors], dtype=np.float64
    ).reshape(-1, 3)
    return hi, lo


def exact_egg(u: ArrayLike, v: ArrayLike) -> Reference:
    """Exact outward unit normals of the egg at (u, v) (each (N,) float, taken exactly).

    From the exercise's expanded polynomials at 50 digits: N = r_u x r_v, oriented away from
    the axis of revolution (the egg is convex, so outward is where the axis is not), and at
    the poles u = 0, 1/2, 1, where r_v = 0, the limit from 1e-30 inside the domain.
    """
    import mpmath

    u = np.asarray(u, dtype=np.float64).ravel()
    v = np.asarray(v, dtype=np.float64).ravel()
    normals, pole = [], np.zeros(u.size, dtype=bool)
    with mpmath.workdps(EXACT_DIGITS):
        offset = mpmath.mpf(POLE_OFFSET)
        for i, (ui, vi) in enumerate(zip(u.tolist(), v.tolist(), strict=True)):
            uu, vv = mpmath.mpf(ui), mpmath.mpf(vi)
            n, p = _egg_cross(uu, vv)
            if all(c == 0 for c in n):
                pole[i] = True
                n, p = _egg_cross(uu - offset if ui == 1 else uu + offset, vv)
            if n[0] * p[0] + n[2] * p[2] < 0:  # towards the axis: flip
                n = [-c for c in n]
            length = mpmath.sqrt(mpmath.fsum(c * c for c in n))
            normals.append([c / length for c in n])
    hi, lo = _split(normals)
    return Reference(hi, lo, pole)


def _egg_cross(u: object, v: object) -> tuple[list, list]:
    """r_u x r_v and the point, exact (mpmath), at (u, v)."""
    import mpmath

    f, df = _poly(_EGG_F, u)
    g, dg = _poly(_EGG_G, u)
    c, s = mpmath.cospi(v), mpmath.sinpi(v)
    r_u = [df * c, dg, df * s]
    r_v = [-mpmath.pi * f * s, mpmath.mpf(0), mpmath.pi * f * c]
    return _cross(r_u, r_v), [f * c, g, f * s]


def exact_teapot(nets: np.ndarray, u: ArrayLike, v: ArrayLike) -> Reference:
    """Exact unit normals dP/dv x dP/du of bicubic Bezier patches (freeglut's orientation).

    Parameters
    ----------
    nets : (N, 4, 4, 3) float64, each point's control net [i along u, j along v], exact
    u, v : (N,) parameters

    Where dP/dv x dP/du is exactly zero (a collapsed row) the limit is taken 1e-30 inside.
    """
    import mpmath

    u = np.asarray(u, dtype=np.float64).ravel()
    v = np.asarray(v, dtype=np.float64).ravel()
    normals, pole = [], np.zeros(u.size, dtype=bool)
    with mpmath.workdps(EXACT_DIGITS):
        offset = mpmath.mpf(POLE_OFFSET)
        for i in range(u.size):
            net = [
                [[mpmath.mpf(float(x)) for x in nets[i, a, b]] for b in range(4)] for a in range(4)
            ]
            uu, vv = mpmath.mpf(float(u[i])), mpmath.mpf(float(v[i]))
            n = _bezier_normal(net, uu, vv)
            if all(c == 0 for c in n):
                pole[i] = True
                n = _bezier_normal(net, uu + offset if u[i] < 0.5 else uu - offset, vv)
            length = mpmath.sqrt(mpmath.fsum(c * c for c in n))
            normals.append([c / length for c in n])
    hi, lo = _split(normals)
    return Reference(hi, lo, pole)


def _bernstein(s: object) -> tuple[list, list]:
    """Cubic Bernstein weights at s and their derivatives (mpmath)."""
    t = 1 - s
    return [t**3, 3 * s * t**2, 3 * s**2 * t, s**3], [
        -3 * t**2,
        3 * t**2 - 6 * s * t,
        6 * s * t - 3 * s**2,
        3 * s**2,
    ]


def _bezier_normal(net: list, u: object, v: object) -> list:
    """dP/dv x dP/du of a bicubic patch (mpmath)."""
    bu, du = _bernstein(u)
    bv, dv = _bernstein(v)
    p_u = [sum(du[a] * bv[b] * net[a][b][k] for a in range(4) for b in range(4)) for k in range(3)]
    p_v = [sum(bu[a] * dv[b] * net[a][b][k] for a in range(4) for b in range(4)) for k in range(3)]
    return _cross(p_v, p_u)


# ---------------------------------------------------------------------------- verdicts


FAILURE_KINDS = ("nan", "zero", "inward")


def classify(estimate: np.ndarray, reference: Reference) -> dict[str, np.ndarray]:
    """Which estimated normals (N, 3) fail, and how: non-finite, zero-length, or inward
    (more than 90 degrees from the exact outward normal). Returns a bool (N,) per kind."""
    est = np.asarray(estimate, dtype=np.float64)
    finite = np.all(np.isfinite(est), axis=-1)
    with np.errstate(invalid="ignore"):
        zero = finite & (np.sum(est * est, axis=-1) == 0)
        inward = finite & ~zero & (np.sum(est * reference.hi, axis=-1) < 0)
    return {"nan": ~finite, "zero": zero, "inward": inward}
