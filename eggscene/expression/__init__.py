"""The expression language of parametric shapes: parse, differentiate, evaluate on a grid.

An expression is a formula in `u` and `v`: numbers, `u`, `v`, `pi`, `e`, `+ - * / **`, unary
minus, parentheses and the functions in `FUNCTIONS`. It is parsed by Python's `ast` and
then copied, node by node, through a whitelist into its own tree (`Node`), so the
source is never compiled or run: a name, attribute, call, string, subscript, lambda or
comprehension outside the list is a `ExpressionError` at its character. Numbers are floats
from the start (never Python integers, whose `9**9**9` would take forever), and a constant
part that overflows (`10**400`) is refused at its place while parsing.

Sums and products are n-ary nodes, so `u + u + ... + u` is one level deep: the tree's depth
is its nesting (parentheses, calls, powers, unary minus), at most `MAX_DEPTH`, and every
recursive walk below stays far from Python's recursion limit.

`derivative(node, "u")` is symbolic and exact, a graph sharing its parts (linear in the
formula's size, `dag`); `evaluate(node, u, v, backend)` works for
numpy float or complex arrays (`numpy_backend()`, complex step too), Python floats (`MATH`)
and mpmath numbers (`mpmath_backend()`). `bounded(node, box)` proves a formula finite on a
whole parameter box by interval arithmetic, without numpy (`eggscene check` imports none).
Numbers and pi, e are float64 as written.
"""

from eggscene.expression.dag import Program, program
from eggscene.expression.derivative import derivative
from eggscene.expression.evaluate import (
    MATH,
    Backend,
    evaluate,
    evaluate_all,
    first_nonfinite,
    mpmath_backend,
    numpy_backend,
    uses,
)
from eggscene.expression.interval import Interval, bounded
from eggscene.expression.parse import parse
from eggscene.expression.tree import (
    BINARY,
    CONSTANTS,
    FUNCTIONS,
    MAX_DEPTH,
    MAX_LENGTH,
    ONE,
    UNARY,
    VARIABLES,
    ZERO,
    ExpressionError,
    Node,
    num,
)

__all__ = [
    "BINARY", "CONSTANTS", "FUNCTIONS", "MATH", "MAX_DEPTH", "MAX_LENGTH", "ONE", "UNARY",
    "VARIABLES", "ZERO", "Backend", "ExpressionError", "Interval", "Node", "bounded",
    "Program", "derivative", "evaluate", "evaluate_all", "first_nonfinite", "mpmath_backend",
    "num", "numpy_backend", "parse", "program", "uses",
]
