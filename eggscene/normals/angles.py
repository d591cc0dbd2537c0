"""How far a normal is from the exact one: angles in extended precision, and failures.

Angles are atan2(|a x b|, a . b), which stays accurate near 0 where acos(a . b) does not; the
angle to a reference is computed in extended precision so that it resolves 1e-17.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


def angle_between(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Angles in radians between the rows of `a` and `b` (..., 3): atan2(|a x b|, a . b).

    Accurate for small angles (acos(a . b) loses half the digits there) and for vectors of
    any length; 0 for a zero vector.
    """
    a, b = np.asarray(a), np.asarray(b)
    cross = np.cross(a, b)
    return np.arctan2(np.linalg.norm(cross, axis=-1), np.sum(a * b, axis=-1))


def extended() -> type:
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
    wide = extended()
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
            out[i] = float(mpmath.atan2(mpmath.norm(cross(a, t)), mpmath.fdot(a, t)))
    return out


def cross(a: Sequence, b: Sequence) -> list:
    """a x b of two 3-sequences of any numbers (mpmath's: numpy has no such cross)."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


@dataclass(frozen=True, eq=False)
class Reference:
    """Exact outward unit normals at sample points, as (hi, lo) float64 pairs.

    Attributes
    ----------
    hi, lo : (N, 3) float64; hi + lo is the exact normal to ~1e-32 (to ~1e-19 where it came
        from `eggscene.normals.extended`)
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
