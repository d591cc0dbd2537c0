"""An expression's tree (`Node`), the language's limits and names, and its error: what the
parser, the derivatives, the evaluation and the interval bounds share."""

from __future__ import annotations

import math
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
