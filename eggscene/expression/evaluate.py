"""Evaluating an expression tree: numpy float or complex arrays (`numpy_backend()`, complex
step too), Python floats (`MATH`) and mpmath numbers (`mpmath_backend()`); where a value first
stops being finite; and the constant folding that parsing and derivatives share."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from eggscene.expression.dag import Program, program
from eggscene.expression.tree import ExpressionError, Node, num


@dataclass(frozen=True)
class Backend:
    """The functions an evaluation uses: numpy's (float or complex arrays) or mpmath's."""

    functions: Mapping[str, Callable]
    power: Callable
    sign: Callable
    select: Callable


def _math_select(a, b, x, y):  # noqa: ANN001, ANN202
    return x if a <= b else y


def _math_power(a: float, b: float) -> float:
    out = a**b
    if isinstance(out, complex):  # a negative base to a fractional power
        raise ValueError("math domain error")
    return out


MATH = Backend(
    functions={
        "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin,
        "acos": math.acos, "atan": math.atan, "atan2": math.atan2, "sinh": math.sinh,
        "cosh": math.cosh, "tanh": math.tanh, "exp": math.exp, "log": math.log,
        "sqrt": math.sqrt, "abs": abs, "min": min, "max": max,
    },
    power=_math_power,
    sign=lambda a: float((a > 0) - (a < 0)),
    select=_math_select,
)


@functools.lru_cache(maxsize=1)
def numpy_backend() -> Backend:
    """numpy's functions, for float or complex arrays (imported here: `check` needs none)."""
    import numpy as np

    def _np_select(a, b, x, y):  # noqa: ANN001, ANN202
        return np.where(np.real(a) <= np.real(b), x, y)


    def _np_atan2(y, x):  # noqa: ANN001, ANN202
        if np.iscomplexobj(y) or np.iscomplexobj(x):  # analytic continuation, for the complex step
            a, b = np.real(y), np.real(x)
            # scaled by max(|x|, |y|) as the symbolic derivative is: no square overflows
            s = np.maximum(np.abs(a), np.abs(b))
            xs, ys = b / s, a / s
            step = (xs * np.imag(y) - ys * np.imag(x)) / s / (xs * xs + ys * ys)
            return np.arctan2(a, b) + step * 1j
        return np.arctan2(y, x)


    def _np_abs(a):  # noqa: ANN001, ANN202
        return np.where(np.real(a) < 0, -a, a) if np.iscomplexobj(a) else np.abs(a)


    def _np_min(a, b):  # noqa: ANN001, ANN202
        return np.where(np.real(a) <= np.real(b), a, b)


    def _np_max(a, b):  # noqa: ANN001, ANN202
        return np.where(np.real(a) >= np.real(b), a, b)


    return Backend(
        functions={
            "sin": np.sin, "cos": np.cos, "tan": np.tan, "asin": np.arcsin, "acos": np.arccos,
            "atan": np.arctan, "atan2": _np_atan2, "sinh": np.sinh, "cosh": np.cosh,
            "tanh": np.tanh, "exp": np.exp, "log": np.log, "sqrt": np.sqrt, "abs": _np_abs,
            "min": _np_min, "max": _np_max,
        },
        power=np.power,
        sign=np.sign,
        select=_np_select,
    )


def _mpmath_backend() -> Backend:
    import mpmath

    def select(a, b, x, y):  # noqa: ANN001, ANN202
        return x if a <= b else y

    return Backend(
        functions={
            "sin": mpmath.sin, "cos": mpmath.cos, "tan": mpmath.tan, "asin": mpmath.asin,
            "acos": mpmath.acos, "atan": mpmath.atan, "atan2": mpmath.atan2,
            "sinh": mpmath.sinh, "cosh": mpmath.cosh, "tanh": mpmath.tanh, "exp": mpmath.exp,
            "log": mpmath.log, "sqrt": mpmath.sqrt, "abs": abs, "min": min, "max": max,
        },
        power=lambda a, b: mpmath.power(a, b),
        sign=mpmath.sign,
        select=select,
    )


def mpmath_backend() -> Backend:
    """The backend for mpmath numbers (at `mpmath.mp.dps` digits)."""
    return _mpmath_backend()


def evaluate(node: Node, u, v, backend: Backend | None = None,  # noqa: ANN001
             trace: Callable[[Node, object, tuple], None] | None = None) -> object:  # fmt: skip
    """`node` at (u, v): numpy arrays (broadcast; float or complex) or mpmath numbers.

    `trace(node, value, argument values)`, if given, sees every node's value as it is made
    (to find where a value first stops being finite).
    """
    return evaluate_all(program([node]), u, v, backend, trace)[0]


def evaluate_all(code: Program, u, v, backend: Backend | None = None,  # noqa: ANN001
                 trace: Callable[[Node, object, tuple], None] | None = None) -> list:  # fmt: skip
    """The value of each of `code`'s roots at (u, v), each distinct node computed once and
    its value dropped after its last use (`eggscene.expression.dag`)."""
    backend = backend or numpy_backend()
    values: list[object] = [None] * code.size
    for k, node in enumerate(code.steps):
        args = [values[a] for a in code.args[k]]
        values[k] = out = _step(node, args, u, v, backend)
        if trace is not None:
            trace(node, out, tuple(args))
        for a in code.free[k]:
            values[a] = None
    return [values[r] for r in code.roots]


def _step(node: Node, args: list, u, v, backend: Backend) -> object:  # noqa: ANN001
    op = node.op
    if op == "num":
        return node.value
    if op == "var":
        return u if node.name == "u" else v
    if op == "neg":
        return -args[0]
    if op == "sum":
        out = args[0] if node.signs[0] == 1 else -args[0]
        for x, s in zip(args[1:], node.signs[1:], strict=True):
            out = out + x if s == 1 else out - x
        return out
    if op == "prod":
        # In the order written, as the interval bounds go (`interval._interval`): a bound
        # proven for `a * b / c` holds for the values only if they are made the same way.
        out = args[0] if node.signs[0] == 1 else 1.0 / args[0]
        for x, p in zip(args[1:], node.signs[1:], strict=True):
            out = out * x if p == 1 else out / x
        return out
    if op == "pow":
        return _power(backend, node, args[0], args[1])
    if op == "sign":
        return backend.sign(args[0])
    if op == "select":
        return backend.select(*args)
    return backend.functions[op](*args)


def _power(backend: Backend, node: Node, base, exponent):  # noqa: ANN001, ANN202
    e = node.args[1]
    if e.is_const and float(e.value).is_integer() and abs(e.value) <= 64 and backend is not MATH:
        # an integer power of a negative base is real (numpy's float power would agree; a
        # complex base must not go through log, which would cost the complex step digits)
        k = int(e.value)
        out = 1.0
        b = base
        for _ in range(abs(k)):
            out = out * b
        return 1.0 / out if k < 0 else out
    return backend.power(base, exponent)


def uses(node: Node) -> set[str]:
    """The variables `node` depends on."""
    return {n.name for n in program([node]).steps if n.op == "var"}


def first_nonfinite(node: Node, u, v, limit: float = math.inf  # noqa: ANN001
                    ) -> tuple[Node, int, float] | None:  # fmt: skip
    """(the innermost node whose value first stops being finite, the flat index of a point
    where it does, that value), or None when `node` is finite on all of (u, v) (broadcast).
    A root finite everywhere but beyond `limit` somewhere gives, at its first such point, the
    innermost part beyond the limit whose arguments are within it."""
    import numpy as np

    shape = np.broadcast_shapes(np.shape(u), np.shape(v))
    found: list[tuple[Node, int, float]] = []

    def trace(n: Node, value: object, args: tuple) -> None:
        if found or n.op in ("num", "var"):
            return
        bad = ~np.isfinite(value)
        if not bad.any():
            return
        bad = np.broadcast_to(bad, shape).copy()
        for a in args:
            bad &= np.broadcast_to(np.isfinite(a), shape)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            found.append((n, i, complex(np.broadcast_to(value, shape).reshape(-1)[i]).real))

    with np.errstate(all="ignore"):
        (value,) = evaluate_all(program([node]), u, v, numpy_backend(), trace)
    if found:
        return found[0]
    big = np.broadcast_to(np.abs(value) > limit, shape)
    if not big.any():
        return None
    i = int(np.flatnonzero(big)[0])
    ui, vi = (np.broadcast_to(x, shape).reshape(-1)[i] for x in (u, v))
    over: list[tuple[Node, float]] = []  # at that point: the first part beyond the limit

    def beyond(n: Node, x: object, args: tuple) -> None:
        # a constant beyond the limit is fine on its own (u * 1e35 / 1e10 is not beyond)
        if not over and n.args and abs(x) > limit and all(
                abs(a) <= limit for a, an in zip(args, n.args, strict=True) if an.args):
            over.append((n, float(np.real(x))))

    with np.errstate(all="ignore"):
        evaluate_all(program([node]), ui, vi, numpy_backend(), beyond)
    part, x = over[0] if over else (node, float(np.broadcast_to(value, shape).reshape(-1)[i]))
    return part, i, x


def fold(node: Node, converter: object = None) -> Node:
    """`node` with constant arguments computed now; overflow there is an error at `node`."""
    if node.args and all(a.is_const for a in node.args):
        try:
            x = float(evaluate(node, 0.0, 0.0, MATH))
        except (OverflowError, ValueError, ZeroDivisionError):
            x = math.nan
        if not math.isfinite(x):
            raise ExpressionError("this constant part overflows or is undefined "
                                  f"({x:g} in float64)", node.offset)  # fmt: skip
        return num(x, node.offset)
    return node
