"""Exact normals, mpmath at `EXACT_DIGITS` significant digits, one point at a time.

The egg's from the exercise's expanded polynomials (independent of
`eggscene.geometry.egg`'s factored ones), the teapot's from its control points, a parametric
shape's from its formulas' symbolic derivatives. Where r_u x r_v vanishes (the egg's poles,
the teapot's collapsed rows, a parametric pole) the reference is its limit, taken a tiny step
inside the domain. Slow (about a millisecond a point): `eggscene.normals.extended` gives the
same references vectorised in long double, and these confirm it where it matters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from eggscene.normals.angles import Reference, cross

EXACT_DIGITS = 50
POLE_OFFSET = "1e-30"
"""How far from a pole (in the parameter) the reference takes its limit normal."""
PARAMETRIC_POLE_STEP = 1e-20
"""A parametric pole's limit: evaluated this far inside (in the parameter; larger than
POLE_OFFSET since a user's formula may lose digits there, still far below any grid step)."""

# The exercise's polynomials, ascending powers of u: f(u) = x / cos(pi v), g(u) = y.
_EGG_F = (0, -45, 180, -270, 225, -90)
_EGG_G = (0, 0, 160, -320, 160)


def _poly(coefficients: Sequence[int], u: object) -> tuple[object, object]:
    """The polynomial and its derivative at u (mpmath), ascending coefficients."""
    import mpmath

    value = mpmath.polyval(list(coefficients), u, asc=True)
    slope = mpmath.polyval([k * c for k, c in enumerate(coefficients)][1:], u, asc=True)
    return value, slope


def split(vectors: list[list]) -> tuple[np.ndarray, np.ndarray]:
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
    hi, lo = split(normals)
    return Reference(hi, lo, pole)


def _egg_cross(u: object, v: object) -> tuple[list, list]:
    """r_u x r_v and the point, exact (mpmath), at (u, v)."""
    import mpmath

    f, df = _poly(_EGG_F, u)
    g, dg = _poly(_EGG_G, u)
    c, s = mpmath.cospi(v), mpmath.sinpi(v)
    r_u = [df * c, dg, df * s]
    r_v = [-mpmath.pi * f * s, mpmath.mpf(0), mpmath.pi * f * c]
    return cross(r_u, r_v), [f * c, g, f * s]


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
    hi, lo = split(normals)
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
    return cross(p_v, p_u)


def exact_parametric(shape: object, u: ArrayLike, v: ArrayLike,
                     cell_flip: np.ndarray) -> Reference:  # fmt: skip
    """r_u x r_v of a parametric shape at (u, v), unit, from its symbolic derivatives, times
    the +-1 orientation of the grid cell each point is in (`cell_flip`, the grid's per-sample
    flip, whose [i, j] is cell (i, j)'s); where it vanishes (a pole), its limit
    `PARAMETRIC_POLE_STEP` inside the domain, oriented as the cell on that side."""
    import mpmath

    import eggscene.expression as ex
    from eggscene.geometry import parametric

    u = np.asarray(u, dtype=np.float64).ravel()
    v = np.asarray(v, dtype=np.float64).ravel()
    s = parametric.of(shape)
    (u0, u1), (v0, v1) = shape.u_range, shape.v_range
    backend = ex.mpmath_backend()
    nu, nv = shape.grid
    out, pole = [], np.zeros(u.size, dtype=bool)
    with mpmath.workdps(EXACT_DIGITS):

        def partials(a: object, b: object) -> tuple[list, list]:
            return ([ex.evaluate(t, a, b, backend) for t in s.r_u],
                    [ex.evaluate(t, a, b, backend) for t in s.r_v])  # fmt: skip

        for k, (a, b) in enumerate(zip(u.tolist(), v.tolist(), strict=True)):
            tu, tv = (a - u0) / (u1 - u0) * nu, (b - v0) / (v1 - v0) * nv  # in cells
            ci, cj = min(max(math.floor(tu), 0), nu - 1), min(max(math.floor(tv), 0), nv - 1)
            a, b = mpmath.mpf(a), mpmath.mpf(b)
            r_u, r_v = partials(a, b)
            n = cross(r_u, r_v)
            size_u, size_v = (mpmath.sqrt(mpmath.fsum(c * c for c in x)) for x in (r_u, r_v))
            if mpmath.sqrt(mpmath.fsum(c * c for c in n)) <= mpmath.mpf("1e-35") * (
                    size_u**2 + size_v**2) or all(c == 0 for c in n):  # fmt: skip
                pole[k] = True
                step = mpmath.mpf(PARAMETRIC_POLE_STEP)
                if size_v <= size_u:  # a collapsed row: step along u, into the domain
                    up = tu < nu / 2
                    a = a + (step if up else -step) * (u1 - u0)
                    ci = min(max(math.ceil(tu) if up else math.ceil(tu) - 1, 0), nu - 1)
                else:
                    up = tv < nv / 2
                    b = b + (step if up else -step) * (v1 - v0)
                    cj = min(max(math.ceil(tv) if up else math.ceil(tv) - 1, 0), nv - 1)
                n = cross(*partials(a, b))
            length = mpmath.sqrt(mpmath.fsum(c * c for c in n))
            out.append(
                [c * int(cell_flip[ci, cj]) / length if length else mpmath.mpf(0) for c in n]
            )
    hi, lo = split(out)
    return Reference(hi, lo, pole)
