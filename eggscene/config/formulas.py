"""Readers for formulas (`Expression`) and grids (`Grid`): a formula's problems are placed at
their character inside the YAML scalar, not at its start.

`objects[0].x: "sn(u)"` gives `torus.yaml:5:12: objects[0].x: unknown function 'sn' (did
you mean 'sin'?)`, column 12 being the `s` in the file. The offset inside the string maps to
the file exactly for plain scalars, quoted ones without escapes and literal blocks (`|`);
otherwise (escapes, folded lines) to the scalar's start.
"""

from __future__ import annotations

from yaml.nodes import Node, ScalarNode, SequenceNode

from eggscene.config import yamltree
from eggscene.config.expression import ExpressionError, parse
from eggscene.config.readers import Validator, describe
from eggscene.errors import Problem
from eggscene.scene.fields import Expression, Field, Grid

EXAMPLE = '"(3 + cos(2*pi*v)) * cos(2*pi*u)"'


def read(r: Validator, f: Field, node: Node, path: str) -> object:
    """`node`'s value for an `Expression` or `Grid` field, or None where it is wrong."""
    if isinstance(f.kind, Grid):
        return _grid(r, f.kind, node, path)
    assert isinstance(f.kind, Expression)
    if f.kind.count == 1:
        return formula(r, node, path)
    if not isinstance(node, SequenceNode) or len(node.value) != f.kind.count:
        example = ", ".join(['"cos(u)"'] * f.kind.count)
        r.error(node, path, f"expected a list of {f.kind.count} formulas, got "
                f"{describe(node)}", f"e.g. [{example}]")
        return None
    out = [formula(r, item, f"{path}[{i}]") for i, item in enumerate(node.value)]
    return None if any(x is None for x in out) else tuple(out)


def formula(r: Validator, node: Node, path: str) -> str | None:
    """The source of a formula, after parsing it; its problems placed inside the scalar."""
    value = r.value(node)
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = str(value)  # `z: 0` is the formula 0
    if not isinstance(value, str) or not isinstance(node, ScalarNode):
        r.error(node, path, f"expected a formula in u and v, got {describe(node)}",
                f"e.g. {EXAMPLE}")
        return None
    try:
        parse(value)
    except ExpressionError as error:
        line, column = place_in(node, error.offset, r.file)
        r.problems.append(Problem(yamltree.place_of(node, r.file).file, line, column, path,
                                  error.message, error.hint))  # fmt: skip
        return None
    return value


def place_in(node: ScalarNode, offset: int, file: str) -> tuple[int, int]:
    """(1-based line, column) in the file of character `offset` of `node`'s value."""
    start = yamltree.place_of(node, file)
    line, column = start.line or 1, start.column or 1
    buffer = getattr(node.start_mark, "buffer", None)
    if not isinstance(buffer, str):
        return line, column
    raw = buffer[node.start_mark.index : node.end_mark.index].rstrip("\0")
    value = node.value
    if node.style in ('"', "'") and raw[1:-1] == value and "\n" not in value:
        return line, column + 1 + offset
    if node.style is None and raw == value and "\n" not in value:
        return line, column + offset
    if node.style == "|":
        rows = raw.split("\n")[1:]  # the header line `|` first
        before = value[:offset]
        k = before.count("\n")
        if k < len(rows):
            indent = len(rows[k]) - len(value.split("\n")[k])  # the block's indentation
            return line + 1 + k, indent + 1 + len(before) - (before.rfind("\n") + 1)
    return line, column


def _grid(r: Validator, kind: Grid, node: Node, path: str) -> tuple[int, int] | None:
    limits = {"low": kind.low, "high": kind.high, "integer": True}
    if isinstance(node, SequenceNode):
        pair = r.numbers(node, path, 2, None, example=(64, 32), **limits)
        return None if pair is None else (int(pair[0]), int(pair[1]))
    n = r.number(node, path, None, **limits)
    return None if n is None else (int(n), int(n))
