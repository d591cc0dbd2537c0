"""Normals from positions alone: numerical partial derivatives and their cross product.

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
error of its own of size eps u / h). `eggscene normals` measures a parametric shape's
positions with two of them, an independent check of its symbolic derivatives; the study
`python -m tools.normals` sweeps them all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

Position = Callable[[np.ndarray, np.ndarray, np.dtype], np.ndarray]
"""position(u, v, dtype) -> (..., 3) points of a surface, computed in `dtype`."""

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
