"""Symbolic derivatives of an expression tree: exact, simplified where a part is constant,
each new node at the character of the node it came from."""

from __future__ import annotations

from collections.abc import Callable

from eggscene.expression.evaluate import fold as _fold
from eggscene.expression.tree import ONE, ZERO, Node, num


def derivative(node: Node, var: str, memo: dict | None = None) -> Node:
    """d node / d var (symbolic, exact; simplified where a part is constant), as a graph
    that shares its sub-expressions with `node` and with itself.

    Each distinct node is differentiated once (`memo`, by identity: pass one dict to share
    the work between the derivatives of several formulas), so that the result has at most a
    few nodes for each of `node`'s and costs linear time: a product's factors are used
    again, never differentiated again (as a tree, a 25-level formula's derivative would
    have billions of nodes).
    """
    memo = {} if memo is None else memo
    found = memo.get(id(node))
    if found is not None:
        return found[1]
    out = _derivative(node, var, memo)
    memo[id(node)] = (node, out)  # the node kept alive, so that its id is not reused
    return out


def _derivative(node: Node, var: str, memo: dict) -> Node:  # noqa: C901, PLR0911, PLR0912
    op, a = node.op, node.args
    at = node.offset
    if op == "num":
        return ZERO
    if op == "var":
        return ONE if node.name == var else ZERO
    d = [derivative(x, var, memo) for x in a]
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
        dl, dr = derivative(left, var, memo), derivative(right, var, memo)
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
    if op in _BOUNDED:  # in terms of the node itself: bounded, so no 0 * inf further on
        return _prod([_BOUNDED[op](node, at), d[0]], [1, 1], at) if not _is_zero(d[0]) else ZERO
    f = _DERIVATIVES.get(op)
    if f is not None:
        return _prod([f(x, at), d[0]], [1, 1], at) if not _is_zero(d[0]) else ZERO
    if op == "atan2":
        return _atan2(*a, *d, at)
    if op == "atan":  # x' / (1 + x^2), as atan2(x, 1)'s: 1 + x^2 overflows past 1e154
        return _atan2(x, ONE, d[0], ZERO, at)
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
    "sinh": lambda x, at: _call("cosh", x, at=at),
    "cosh": lambda x, at: _call("sinh", x, at=at),
    "exp": lambda x, at: _call("exp", x, at=at),
    "log": lambda x, at: _prod([x], [-1], at),
    "sqrt": lambda x, at: _prod([num(2.0), _call("sqrt", x, at=at)], [-1, -1], at),
    "abs": lambda x, at: _call("sign", x, at=at),
}


# tanh' written with tanh itself: 1 / cosh(x)^2 is 1 / inf = 0 past |x| = 710, and the next
# derivative's cosh^-3 sinh then 0 * inf = NaN; 1 - tanh^2 stays within [0, 1].
_BOUNDED: dict[str, Callable[[Node, int], Node]] = {
    "tanh": lambda t, at: _sum([ONE, _prod([t, t], [1, 1], at)], [1, -1], at),
}


def _atan2(y: Node, x: Node, dy: Node, dx: Node, at: int) -> Node:
    """d atan2(y, x) = (x y' - y x') / (x^2 + y^2), with x and y first divided by
    s = max(|x|, |y|), so that no square overflows (atan2(u, 1e300): 1e600) or underflows
    (atan2(1e-300 u, 1e-300 v): 0 / 0): (x/s y' - y/s x') / s / ((x/s)^2 + (y/s)^2)."""
    s = Node("max", (_call("abs", x, at=at), _call("abs", y, at=at)), offset=at)
    xs, ys = _prod([x, s], [1, -1], at), _prod([y, s], [1, -1], at)
    top = _sum([_prod([xs, dy], [1, 1], at), _prod([ys, dx], [1, 1], at)], [1, -1], at)
    square = _sum([_prod([xs, xs], [1, 1], at), _prod([ys, ys], [1, 1], at)], [1, 1], at)
    return _prod([top, s, square], [1, -1, -1], at)  # in this order: each step bounded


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
