"""Interval bounds: whether a formula is proven finite on a whole parameter box, in pure
Python (interval arithmetic), so that `eggscene check` needs no numpy for it."""

from __future__ import annotations

import math

from eggscene.expression.dag import program
from eggscene.expression.tree import Node

Interval = tuple[float, float]
_UNBOUNDED: Interval = (-math.inf, math.inf)


def bounded(node: Node, u: Interval, v: Interval, limit: float = math.inf) -> bool:
    """Whether `node` is proven finite, and within +-`limit`, for every u, v in the boxes
    (interval arithmetic, pure Python). False means "not proven": the caller evaluates the
    grid to find out."""
    code = program([node])
    values: list[Interval | None] = [None] * code.size
    try:
        for k, n in enumerate(code.steps):
            low, high = _interval(n, [values[a] for a in code.args[k]], u, v)
            if math.isnan(low) or math.isnan(high):  # 0 * inf, inf - inf: no bound at all
                low, high = _UNBOUNDED
            values[k] = (low, high)
    except (OverflowError, ValueError, ZeroDivisionError):
        return False
    low, high = values[code.roots[0]]
    return math.isfinite(low) and math.isfinite(high) and max(-low, high) <= limit


def _interval(node: Node, a: list, u: Interval, v: Interval  # noqa: C901, PLR0911, PLR0912
              ) -> Interval:  # fmt: skip
    """`node`'s interval from its arguments' intervals `a`."""
    op = node.op
    if op == "num":
        return node.value, node.value
    if op == "var":
        return u if node.name == "u" else v
    for lo, hi in a:
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return _UNBOUNDED
    if op == "neg":
        return -a[0][1], -a[0][0]
    if op == "sum":
        lo = hi = 0.0
        for (x0, x1), s in zip(a, node.signs, strict=True):
            lo, hi = (lo + x0, hi + x1) if s == 1 else (lo - x1, hi - x0)
        return lo, hi
    if op == "prod":
        out: Interval = (1.0, 1.0)
        for x, p in zip(a, node.signs, strict=True):
            if p == -1:
                if x[0] <= 0 <= x[1]:
                    return _UNBOUNDED  # a division by an interval holding 0
                x = (1 / x[1], 1 / x[0])
            products = [out[0] * x[0], out[0] * x[1], out[1] * x[0], out[1] * x[1]]
            out = (min(products), max(products))
        return out
    if op == "pow":
        (b0, b1), (e0, e1) = a
        if e0 == e1 and float(e0).is_integer() and abs(e0) <= 64:
            k = int(e0)
            if k < 0 and b0 <= 0 <= b1:
                return _UNBOUNDED
            ends = [b0**k, b1**k]
            lo, hi = min(ends), max(ends)
            if k % 2 == 0 and b0 <= 0 <= b1:
                lo = 0.0 if k > 0 else lo
            return lo, hi
        if b0 > 0:
            ends = [b0**e0, b0**e1, b1**e0, b1**e1]
            return min(ends), max(ends)
        return _UNBOUNDED
    x0, x1 = a[0]
    if op in ("sin", "cos"):
        return -1.0, 1.0
    if op in ("atan", "atan2"):
        return -math.pi, math.pi
    if op == "tanh":
        return -1.0, 1.0
    if op == "sign":
        return -1.0, 1.0
    if op in ("asin", "acos"):
        return (-math.pi, math.pi) if -1 <= x0 and x1 <= 1 else _UNBOUNDED
    if op in ("exp", "sinh"):
        f = math.exp if op == "exp" else math.sinh
        return f(x0), f(x1)
    if op == "cosh":
        return 1.0, max(math.cosh(x0), math.cosh(x1))
    if op == "log":
        return (math.log(x0), math.log(x1)) if x0 > 0 else _UNBOUNDED
    if op == "sqrt":
        return (math.sqrt(x0), math.sqrt(x1)) if x0 >= 0 else _UNBOUNDED
    if op == "abs":
        return (0.0 if x0 <= 0 <= x1 else min(abs(x0), abs(x1))), max(abs(x0), abs(x1))
    if op in ("min", "max", "select"):
        ends = [e for pair in a[-2:] for e in pair] if op == "select" else [x0, x1, *a[1]]
        return min(ends), max(ends)
    return _UNBOUNDED  # tan: not worth bounding
