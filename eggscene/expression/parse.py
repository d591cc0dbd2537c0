"""Parsing: a formula's source, through Python's `ast` and a whitelist, into a `Node` tree;
never compiled or run, every problem an `ExpressionError` at its character."""

from __future__ import annotations

import ast
import dataclasses
import math

from eggscene.expression import mistakes
from eggscene.expression.evaluate import fold as _fold
from eggscene.expression.tree import (
    BINARY,
    CONSTANTS,
    FUNCTIONS,
    MAX_DEPTH,
    MAX_LENGTH,
    VARIABLES,
    ExpressionError,
    Node,
    num,
)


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
    mistake = mistakes.juxtaposed(flat)  # `2u`, `pi u`: before Python calls them syntax
    if mistake is not None:
        raise mistake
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

    def span(self, node: ast.AST) -> tuple[int, int]:
        """(start, end) of `node` in the stripped source."""
        return (_offset(self.source, node.lineno, node.col_offset),
                _offset(self.source, node.end_lineno, node.end_col_offset))  # fmt: skip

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
        if isinstance(node, ast.BinOp) and type(node.op) in _SYMBOLS:  # `^`: at the operator
            error = mistakes.operator(self.source, _SYMBOLS[type(node.op)], self.span(node.left),
                                      self.span(node.right))  # fmt: skip
            error.offset += self.lead
            raise error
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


_SYMBOLS = {ast.BitXor: "^", ast.FloorDiv: "//", ast.Mod: "%", ast.BitAnd: "&", ast.BitOr: "|",
            ast.LShift: "<<", ast.RShift: ">>", ast.MatMult: "@"}  # fmt: skip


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

