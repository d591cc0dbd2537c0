"""Which mistakes explain a student's values: the reference with one change after another
(`grade.formula`), each kept when it explains a good share of what is left. No GL here.

A good method for a handful of typical mistakes, far better than any image metric: every
candidate is evaluated on the same inputs as the student's function, so a candidate that
is the student's formula matches it to float32 rounding everywhere, and one that is not
leaves inputs unexplained. Ranked greedily, the change that removes the most error first:
that is "most likely first", and a function with two mistakes gets both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eggscene.grade.formula import term
from eggscene.grade.inputs import Inputs
from eggscene.grade.mistakes import VARIANTS, Variant

TOLERANCE = 2e-3
"""float32 against float64: an input matches when every channel is within TOLERANCE *
(1 + |reference|). pow at a large exponent and normalize near grazing stay inside it."""

NOISE = 0.001
"""The share of inputs that may differ without a finding (a correct function computed in
another order rounds differently where the formula is steep)."""

ACCEPT = 0.2
"""A change is kept when it removes at least this share of the error that is left."""


@dataclass(frozen=True)
class Diagnosis:
    """What the values say: the changes that explain them, most likely first, each with the
    input where it shows most; the inputs where the values are not finite; and those that
    no change explains."""

    changes: tuple[tuple[Variant, int], ...]
    not_finite: np.ndarray  # (N,) bool
    unexplained: np.ndarray  # (N,) bool


def error(expected: np.ndarray, got: np.ndarray) -> np.ndarray:
    """(N,) each input's largest channel error, relative to TOLERANCE's scale, at most 1e3."""
    with np.errstate(invalid="ignore", over="ignore"):
        e = np.abs(expected - got) / (1.0 + np.abs(expected))
    return np.minimum(np.nan_to_num(e, nan=1e3, posinf=1e3).max(axis=1), 1e3)


def diagnose(x: Inputs, got: np.ndarray, model: str, limit: int = 6) -> Diagnosis:
    """The changes to the reference (under `model`) that explain the student's `got` (N, 3)
    on inputs `x`, at most `limit` of them."""
    got = np.asarray(got, dtype=np.float64)
    finite = np.isfinite(got).all(axis=1)
    chosen: list[tuple[Variant, int]] = []
    names: list[str] = []
    current = error(term(x, model), got)
    current[~finite] = 0.0  # reported as `nan`, not as what they would have been
    while (current > TOLERANCE).mean() > NOISE and len(chosen) < limit:
        total = np.minimum(current, 1.0).sum()
        best, best_total, best_error = None, total, current
        for variant in VARIANTS:
            if variant.name in names:
                continue
            e = error(term(x, model, [*names, variant.name]), got)
            e[~finite] = 0.0
            t = np.minimum(e, 1.0).sum()
            if t < best_total:
                best, best_total, best_error = variant, t, e
        if best is None or total - best_total < ACCEPT * total:
            break
        # where it shows: the input it explains whose error was the largest
        explained = (current > TOLERANCE) & (best_error <= TOLERANCE)
        where = int(np.argmax(np.where(explained, current, -1.0)))
        chosen.append((best, where))
        names.append(best.name)
        current = best_error
    # two changes of one class (a directional light taken for a point and the reverse) are
    # one mistake: its first, strongest, change names it
    first = {}
    for variant, where in chosen:
        first.setdefault(variant.mistake, (variant, where))
    return Diagnosis(tuple(first.values()), ~finite, current > TOLERANCE)
