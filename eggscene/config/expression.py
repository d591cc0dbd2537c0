"""The expression language of parametric shapes: parse, differentiate, evaluate on a grid.

An expression is a formula in `u` and `v`: numbers, `u`, `v`, `pi`, `e`, `+ - * / **`, unary
minus, parentheses and the functions in `FUNCTIONS`. It is parsed by Python's `ast` and
then copied, node by node, through a whitelist into this module's own tree (`Node`), so the
source is never compiled or run: a name, attribute, call, string, subscript, lambda or
comprehension outside the list is a `ExpressionError` at its character. Numbers are floats
from the start (never Python integers, whose `9**9**9` would take forever), and a constant
part that overflows (`10**400`) is refused at its place while parsing.

Sums and products are n-ary nodes, so `u + u + ... + u` is one level deep: the tree's depth
is its nesting (parentheses, calls, powers, unary minus), at most `MAX_DEPTH`, and every
recursive walk below stays far from Python's recursion limit.

`derivative(node, "u")` is symbolic and exact; `evaluate(node, u, v, backend)` works for
numpy float or complex arrays (`numpy_backend()`, complex step too), Python floats (`MATH`)
and mpmath numbers (`mpmath_backend()`). `bounded(node, box)` proves a formula finite on a
whole parameter box by interval arithmetic, without numpy (`eggscene check` imports none).
Numbers and pi, e are float64 as written.
"""

from __future__ import annotations

import ast
import dataclasses
import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

MAX_LENGTH = 2000  # characters per expression
MAX_DEPTH = 64  # levels of nesting per expression

UNARY = ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp", "log",
         "sqrt", "abs")  # fmt: skip
BINARY = ("atan2", "min", "max", "pow")
FUNCTIONS = UNARY + BINARY
CONSTANTS = {"pi": math.pi, "e": math.e}
VARIABLES = ("u", "v")


class ExpressionError(ValueError):
    """A problem at character `offset` (0-based) of the expression's source."""

    def __init__(self, message: str, offset: int = 0, hint: str | None = None) -> None:
        super().__init__(message)
        self.message, self.offset, self.hint = message, offset, hint


@dataclass(frozen=True, eq=False)
class Node:
    """One node of an expression tree.

    op : "num" (value), "var" (name), "sum" (args, signs +-1), "prod" (args, powers +-1),
        "pow" (base, exponent), "neg", a function name, or the internal "sign" / "select"
        (select(a, b, x, y) = x where a <= b else y) that derivatives use
    offset : the character of the source it came from (derivatives keep their origin's)
    """

    op: str
    args: tuple[Node, ...] = ()
    value: float = 0.0
    name: str = ""
    signs: tuple[int, ...] = ()
    offset: int = 0
    end: int = 0  # one past its last character in the source (0: not from the source)

    @property
    def is_const(self) -> bool:
        return self.op == "num"


def num(x: float, offset: int = 0) -> Node:
    return Node("num", value=float(x), offset=offset)


ZERO, ONE = num(0.0), num(1.0)


# --- parsing -----------------------------------------------------------------------------


def parse(source: str) -> Node:
    """The tree of `source`, or `ExpressionError` at the first problem's character."""
    if not isinstance(source, str):
        raise ExpressionError("an expression must be a string, e.g. \"cos(2*pi*u)\"")
    if len(source) > MAX_LENGTH:
        raise ExpressionError(f"expression is {len(source):,} characters, over the "
                              f"{MAX_LENGTH:,}-character limit", MAX_LENGTH)  # fmt: skip
    if not source.strip():
        raise ExpressionError("empty expression", 0, "e.g. \"cos(2*pi*u)\"")
    _check_brackets(source)
    # A formula may span lines (a YAML block): each line break is a space, one character for
    # one, so offsets still count the characters of `source`.
    flat = source.replace("\r", " ").replace("\n", " ").replace("\t", " ")
    try:
        tree = ast.parse(flat.strip(), mode="eval")  # its brackets are bounded above
    except SyntaxError as error:
        offset = _offset(flat, 1, (error.offset or 1) - 1, False) + _lead(flat)
        raise ExpressionError(f"syntax error: {error.msg}", min(offset, len(source)),
                              "numbers, u, v, pi, e, + - * / **, parentheses and "
                              f"{', '.join(FUNCTIONS)}") from None  # fmt: skip
    except (RecursionError, MemoryError, ValueError) as error:  # ValueError: a NUL byte
        raise ExpressionError(f"cannot parse: {error}", 0) from None
    return _Converter(flat.strip(), _lead(flat)).node(tree.body, 1)


def _lead(source: str) -> int:
    return len(source) - len(source.lstrip())


def _check_brackets(source: str) -> None:
    depth = 0
    for i, ch in enumerate(source):
        if ch in "([{":
            depth += 1
            if depth > MAX_DEPTH:
                raise ExpressionError(f"nests deeper than {MAX_DEPTH} levels", i,
                                      "split the formula or simplify it")  # fmt: skip
        elif ch in ")]}":
            depth -= 1
            if depth < 0:
                raise ExpressionError(f"unmatched {ch!r}", i, "remove it, or add its '('")


def _offset(source: str, lineno: int, col: int, utf8: bool = True) -> int:
    """Character offset of (1-based line, column) in `source`; ast's columns are UTF-8 bytes."""
    lines = source.split("\n")
    line = lines[min(lineno, len(lines)) - 1]
    if utf8:
        col = len(line.encode("utf-8")[:col].decode("utf-8", errors="ignore"))
    return sum(len(x) + 1 for x in lines[: lineno - 1]) + col


class _Converter:
    """Copies an `ast` tree through the whitelist into `Node`s."""

    def __init__(self, source: str, lead: int) -> None:
        self.source, self.lead = source, lead

    def at(self, node: ast.AST) -> int:
        return self.lead + _offset(self.source, node.lineno, node.col_offset)

    def fail(self, node: ast.AST, message: str, hint: str | None = None) -> None:
        at = self.at(node)
        if isinstance(node, ast.Attribute):  # at the dot, not at what comes before it
            at = self.lead + _offset(self.source, node.end_lineno or 1,
                                     node.end_col_offset or 0) - len(node.attr) - 1
        raise ExpressionError(message, at, hint)

    def node(self, node: ast.AST, depth: int) -> Node:
        out = self._node(node, depth)
        if out.end or getattr(node, "end_lineno", None) is None:
            return out
        end = self.lead + _offset(self.source, node.end_lineno, node.end_col_offset)
        return dataclasses.replace(out, offset=self.at(node), end=end)

    def _node(self, node: ast.AST, depth: int) -> Node:
        if depth > MAX_DEPTH:
            self.fail(node, f"nests deeper than {MAX_DEPTH} levels",
                      "split the formula or simplify it")
        at = self.at(node)
        if isinstance(node, ast.Constant):
            value = node.value
            if isinstance(value, bool) or not isinstance(value, int | float):
                self.fail(node, f"{type(value).__name__} {_show(value)} is not allowed",
                          "only numbers, u, v, pi and e")
            try:
                x = float(value)
            except OverflowError:
                x = math.inf
            if not math.isfinite(x):
                self.fail(node, "number too large for a float", "at most about 1.8e308")
            return num(x, at)
        if isinstance(node, ast.Name):
            if node.id in VARIABLES:
                return Node("var", name=node.id, offset=at)
            if node.id in CONSTANTS:
                return num(CONSTANTS[node.id], at)
            if node.id in FUNCTIONS:
                self.fail(node, f"{node.id} is a function", f"call it: {node.id}(u)")
            self.fail(node, f"unknown name {node.id!r}", _suggest(node.id, VARIABLES + tuple(
                CONSTANTS)) or "the variables are u and v, the constants pi and e")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
            inner = self.node(node.operand, depth + 1)
            return inner if isinstance(node.op, ast.UAdd) else _fold(Node("neg", (inner,),
                                                                          offset=at), self)
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add | ast.Sub):
            return self.chain(node, depth, ast.Add, ast.Sub, "sum")
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult | ast.Div):
            return self.chain(node, depth, ast.Mult, ast.Div, "prod")
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            base = self.node(node.left, depth + 1)
            exponent = self.node(node.right, depth + 1)
            return _fold(Node("pow", (base, exponent), offset=at), self)
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        self.fail(node, _what(node) + " is not allowed",
                  "numbers, u, v, pi, e, + - * / **, parentheses and functions")
        raise AssertionError  # fail raised

    def chain(self, node: ast.BinOp, depth: int, plus: type, minus: type, op: str) -> Node:
        """`a + b - c` (or `a * b / c`) as one n-ary node, one level deep."""
        terms: list[tuple[ast.AST, int]] = []
        while isinstance(node, ast.BinOp) and isinstance(node.op, plus | minus):
            terms.append((node.right, 1 if isinstance(node.op, plus) else -1))
            node = node.left
        terms.append((node, 1))
        terms.reverse()
        args = tuple(self.node(t, depth + 1) for t, _ in terms)
        return _fold(Node(op, args, signs=tuple(s for _, s in terms),
                          offset=self.at(node)), self)  # fmt: skip

    def call(self, node: ast.Call, depth: int) -> Node:
        if not isinstance(node.func, ast.Name):
            self.fail(node.func, _what(node.func) + " cannot be called",
                      f"the functions are {', '.join(FUNCTIONS)}")
        name = node.func.id
        if name not in FUNCTIONS:
            self.fail(node.func, f"unknown function {name!r}",
                      _suggest(name, FUNCTIONS) or f"the functions are {', '.join(FUNCTIONS)}")
        if node.keywords:
            self.fail(node.keywords[0].value, f"{name} takes no keyword arguments")
        count = 2 if name in BINARY else 1
        for arg in node.args:
            if isinstance(arg, ast.Starred):
                self.fail(arg, "* arguments are not allowed")
        if len(node.args) != count:
            self.fail(node.func, f"{name} takes {count} argument{'s' * (count > 1)}, "
                      f"got {len(node.args)}", f"e.g. {name}({', '.join(['u', 'v'][:count])})")
        args = tuple(self.node(a, depth + 1) for a in node.args)
        op = "pow" if name == "pow" else name
        return _fold(Node(op, args, offset=self.at(node)), self)


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 20 else text[:17] + "..."


def _what(node: ast.AST) -> str:
    names = {
        ast.Attribute: "an attribute", ast.Subscript: "a subscript", ast.Lambda: "a lambda",
        ast.ListComp: "a comprehension", ast.SetComp: "a comprehension",
        ast.DictComp: "a comprehension", ast.GeneratorExp: "a comprehension",
        ast.Compare: "a comparison", ast.BoolOp: "a boolean operator", ast.IfExp: "if/else",
        ast.List: "a list", ast.Tuple: "a tuple", ast.Dict: "a dict", ast.Set: "a set",
        ast.NamedExpr: "an assignment (:=)", ast.JoinedStr: "a string", ast.Await: "await",
        ast.Yield: "yield", ast.YieldFrom: "yield", ast.Starred: "a * argument",
        ast.Slice: "a slice", ast.FormattedValue: "a string",
    }
    if isinstance(node, ast.BinOp):
        return f"the operator {type(node.op).__name__}"
    if isinstance(node, ast.UnaryOp):
        return f"the operator {type(node.op).__name__}"
    if isinstance(node, ast.Attribute):
        return f"the attribute .{node.attr}"
    return names.get(type(node), type(node).__name__)


def _suggest(word: str, choices: tuple[str, ...]) -> str | None:
    import difflib

    match = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"did you mean {match[0]!r}?" if match else None


def _fold(node: Node, converter: object = None) -> Node:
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


# --- derivatives -------------------------------------------------------------------------


def derivative(node: Node, var: str) -> Node:
    """d node / d var, as a tree (symbolic, exact; simplified where a part is constant)."""
    op, a = node.op, node.args
    at = node.offset
    if op == "num":
        return ZERO
    if op == "var":
        return ONE if node.name == var else ZERO
    d = [derivative(x, var) for x in a]
    if op == "neg":
        return _neg(d[0])
    if op == "sum":
        return _sum([x for x in d], list(node.signs), at)
    if op == "prod":  # halves, so that a long product's derivatives grow as n log n, not n^2
        if len(a) == 1:
            if node.signs[0] == 1:
                return d[0]
            return _neg(_prod([d[0], a[0], a[0]], [1, -1, -1], at))  # d(1/f) = -f' / f^2
        half = len(a) // 2
        left = _prod(list(a[:half]), list(node.signs[:half]), at)
        right = _prod(list(a[half:]), list(node.signs[half:]), at)
        dl, dr = derivative(left, var), derivative(right, var)
        return _sum([_prod([dl, right], [1, 1], at), _prod([left, dr], [1, 1], at)], [1, 1], at)
    if op == "pow":
        base, exponent = a
        db, de = d
        terms = []
        if not _is_zero(db):  # e b^(e - 1) b'
            lower = Node("pow", (base, _sum([exponent, ONE], [1, -1], at)), offset=at)
            terms.append(_prod([exponent, lower, db], [1, 1, 1], at))
        if not _is_zero(de):  # b^e log(b) e'
            terms.append(_prod([node, Node("log", (base,), offset=at), de], [1, 1, 1], at))
        return _sum(terms, [1] * len(terms), at)
    x = a[0]
    f = _DERIVATIVES.get(op)
    if f is not None:
        return _prod([f(x, at), d[0]], [1, 1], at) if not _is_zero(d[0]) else ZERO
    if op == "atan2":  # (x y' - y x') / (x^2 + y^2) for atan2(y, x)
        y, xx = a
        dy, dx = d
        top = _sum([_prod([xx, dy], [1, 1], at), _prod([y, dx], [1, 1], at)], [1, -1], at)
        bottom = _sum([_prod([xx, xx], [1, 1], at), _prod([y, y], [1, 1], at)], [1, 1], at)
        return _prod([top, bottom], [1, -1], at)
    if op in ("min", "max"):
        first, second = (d[0], d[1]) if op == "min" else (d[1], d[0])
        return Node("select", (a[0], a[1], first, second), offset=at)
    if op == "select":
        return Node("select", (a[0], a[1], d[2], d[3]), offset=at)
    if op == "sign":
        return ZERO
    raise AssertionError(op)


def _call(name: str, *args: Node, at: int = 0) -> Node:
    return Node(name, args, offset=at)


_DERIVATIVES: dict[str, Callable[[Node, int], Node]] = {
    "sin": lambda x, at: _call("cos", x, at=at),
    "cos": lambda x, at: _neg(_call("sin", x, at=at)),
    "tan": lambda x, at: _prod([_call("cos", x, at=at)] * 2, [-1, -1], at),
    "asin": lambda x, at: _prod([_call("sqrt", _one_minus_sq(x, at), at=at)], [-1], at),
    "acos": lambda x, at: _neg(_prod([_call("sqrt", _one_minus_sq(x, at), at=at)], [-1], at)),
    "atan": lambda x, at: _prod([_sum([ONE, _prod([x, x], [1, 1], at)], [1, 1], at)], [-1], at),
    "sinh": lambda x, at: _call("cosh", x, at=at),
    "cosh": lambda x, at: _call("sinh", x, at=at),
    "tanh": lambda x, at: _prod([_call("cosh", x, at=at)] * 2, [-1, -1], at),
    "exp": lambda x, at: _call("exp", x, at=at),
    "log": lambda x, at: _prod([x], [-1], at),
    "sqrt": lambda x, at: _prod([num(2.0), _call("sqrt", x, at=at)], [-1, -1], at),
    "abs": lambda x, at: _call("sign", x, at=at),
}


def _one_minus_sq(x: Node, at: int) -> Node:
    return _sum([ONE, _prod([x, x], [1, 1], at)], [1, -1], at)


def _is_zero(node: Node) -> bool:
    return node.is_const and node.value == 0


def _neg(node: Node) -> Node:
    if node.is_const:
        return num(-node.value, node.offset)
    if node.op == "neg":
        return node.args[0]
    return Node("neg", (node,), offset=node.offset)


def _sum(terms: list[Node], signs: list[int], at: int) -> Node:
    kept = [(t, s) for t, s in zip(terms, signs, strict=True) if not _is_zero(t)]
    if not kept:
        return ZERO
    if len(kept) == 1:
        return kept[0][0] if kept[0][1] == 1 else _neg(kept[0][0])
    return _fold(Node("sum", tuple(t for t, _ in kept), signs=tuple(s for _, s in kept),
                      offset=at))


def _prod(factors: list[Node], powers: list[int], at: int) -> Node:
    if any(_is_zero(f) and p == 1 for f, p in zip(factors, powers, strict=True)):
        return ZERO
    kept = [(f, p) for f, p in zip(factors, powers, strict=True)
            if not (f.is_const and f.value == 1)]  # fmt: skip
    if not kept:
        return ONE
    if len(kept) == 1 and kept[0][1] == 1:
        return kept[0][0]
    return _fold(Node("prod", tuple(f for f, _ in kept), signs=tuple(p for _, p in kept),
                      offset=at))


# --- evaluation --------------------------------------------------------------------------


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
            base = np.arctan2(np.real(y), np.real(x))
            return base + (np.real(x) * np.imag(y) - np.real(y) * np.imag(x)) / (
                np.real(x) ** 2 + np.real(y) ** 2) * 1j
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
    backend = backend or numpy_backend()
    op = node.op
    if op == "num":
        return node.value
    if op == "var":
        return u if node.name == "u" else v
    args = [evaluate(a, u, v, backend, trace) for a in node.args]
    if op == "neg":
        out = -args[0]
    elif op == "sum":
        out = args[0] if node.signs[0] == 1 else -args[0]
        for x, s in zip(args[1:], node.signs[1:], strict=True):
            out = out + x if s == 1 else out - x
    elif op == "prod":
        top = [x for x, p in zip(args, node.signs, strict=True) if p == 1]
        out = top[0] if top else 1.0
        for x in top[1:]:
            out = out * x
        for x, p in zip(args, node.signs, strict=True):
            if p == -1:
                out = out / x
    elif op == "pow":
        out = _power(backend, node, args[0], args[1])
    elif op == "sign":
        out = backend.sign(args[0])
    elif op == "select":
        out = backend.select(*args)
    else:
        out = backend.functions[op](*args)
    if trace is not None:
        trace(node, out, tuple(args))
    return out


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
    if node.op == "var":
        return {node.name}
    out: set[str] = set()
    for a in node.args:
        out |= uses(a)
    return out


def first_nonfinite(node: Node, u, v) -> tuple[Node, int, float] | None:  # noqa: ANN001
    """(the innermost node whose value first stops being finite, the flat index of a grid
    point where it does, that value), or None when `node` is finite on all of (u, v)."""
    import numpy as np

    found: list[tuple[Node, int, float]] = []

    def trace(n: Node, value: object, args: tuple) -> None:
        if found:
            return
        value = np.broadcast_to(np.asarray(value), np.broadcast_shapes(u.shape, v.shape))
        bad = ~np.isfinite(value)
        for a in args:
            bad &= np.isfinite(np.broadcast_to(np.asarray(a), bad.shape))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            found.append((n, i, complex(value.reshape(-1)[i]).real))

    with np.errstate(all="ignore"):
        evaluate(node, u, v, numpy_backend(), trace)
    return found[0] if found else None


# --- interval bounds ---------------------------------------------------------------------

Interval = tuple[float, float]
_UNBOUNDED: Interval = (-math.inf, math.inf)


def bounded(node: Node, u: Interval, v: Interval) -> bool:
    """Whether `node` is proven finite for every u, v in the boxes (interval arithmetic, pure
    Python). False means "not proven": the caller evaluates the grid to find out."""
    try:
        low, high = _interval(node, u, v)
    except (OverflowError, ValueError, ZeroDivisionError):
        return False
    return math.isfinite(low) and math.isfinite(high)


def _interval(node: Node, u: Interval, v: Interval) -> Interval:  # noqa: C901, PLR0911, PLR0912
    op = node.op
    if op == "num":
        return node.value, node.value
    if op == "var":
        return u if node.name == "u" else v
    a = [_interval(x, u, v) for x in node.args]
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
