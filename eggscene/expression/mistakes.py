"""The mistakes a student makes writing a formula, said in their words at their place.

Python's parser sees `2u` as "invalid decimal literal" at the start, `pi u` as "invalid
syntax. Perhaps you forgot a comma?", and `cos(v)^2` as a bitwise xor: true of Python, not
of the formula the student meant. Two habits from paper cause nearly all of them, and are
told apart here before the parser sees the text: multiplication written by juxtaposition
(`2u`, `pi u`, `2(u + 1)`, `(u + 1)(v + 1)`, `sin u`) and `^` for a power.
"""

from __future__ import annotations

import keyword
import re

from eggscene.expression.tree import CONSTANTS, FUNCTIONS, VARIABLES, ExpressionError

_TOKEN = re.compile(
    r"(?P<number>0[xXoObB][0-9a-fA-F_]+|(?:\d[\d_]*\.?[\d_]*|\.\d[\d_]*)(?:[eE][-+]?\d+)?j?)"
    r"|(?P<name>[^\W\d]\w*)|(?P<space>\s+)|(?P<op>\*\*|//|<<|>>|.)"
)

def _tokens(source: str) -> list[tuple[str, str, int]]:
    """(kind, text, offset) of each token but spaces: number, name, or op (one symbol)."""
    out = []
    for match in _TOKEN.finditer(source):
        kind = match.lastgroup
        if kind != "space":
            out.append((kind, match.group(), match.start()))
    return out


def _operand_end(kind: str, text: str) -> bool:
    """Whether a token can end an operand: a number, a variable or constant, a `)`."""
    return kind == "number" or text == ")" or (kind == "name" and _value_name(text))


def _value_name(text: str) -> bool:
    return text in VARIABLES or text in CONSTANTS


def _operand_start(kind: str, text: str) -> bool:
    return kind == "number" or text == "(" or (kind == "name" and not keyword.iskeyword(text))


def _bracket(source: str, at: int, step: int) -> int:
    """The offset of the bracket matching the one at `at` (searching by `step`: +1 for a
    `(`, -1 for a `)`), or the end of `source` in that direction."""
    depth, i = 0, at
    while 0 <= i < len(source):
        depth += {"(": 1, ")": -1}.get(source[i], 0) * step
        if depth == 0:
            return i
        i += step
    return len(source) - 1 if step > 0 else 0


def juxtaposed(source: str) -> ExpressionError | None:
    """The first product written without its `*` (`2u`, `pi u`, `2(u+1)`, `(u+1)(v+1)`), or a
    function applied without brackets (`sin u`): an error at the second operand, or None."""
    if "'" in source or '"' in source:  # a string is refused later, as it is
        return None
    tokens = _tokens(source)
    for (kind_a, a, at_a), (kind_b, b, at_b) in zip(tokens, tokens[1:], strict=False):
        if kind_a == "name" and a in FUNCTIONS and kind_b in ("name", "number"):
            return ExpressionError(f"{a} needs brackets around its argument", at_b,
                                   f"write {a}({b})")  # fmt: skip
        if not (_operand_end(kind_a, a) and _operand_start(kind_b, b)):
            continue
        if kind_b == "name" and b not in VARIABLES and b not in CONSTANTS and b not in FUNCTIONS:
            continue  # an unknown name: the parser says so, with a suggestion
        start = at_a
        if a == ")":  # back to its `(`, and the function called there if one is
            start = _bracket(source, at_a, -1)
            called = re.search(r"([^\W\d]\w*)\s*$", source[:start])
            if called and called.group(1) in FUNCTIONS:
                start = called.start(1)
        end = _bracket(source, at_b, +1) + 1 if b == "(" else at_b + len(b)
        if kind_b == "name" and b in FUNCTIONS:  # `2 sin(u)`: through the call's bracket
            bracket = source.find("(", at_b)
            end = _bracket(source, bracket, +1) + 1 if bracket >= 0 else end
        left, right = source[start : at_a + len(a)], source[at_b:end]
        return ExpressionError(f"a * is missing between {left} and {right}", at_b,
                               f"write {left}*{right}: a product needs its *")  # fmt: skip
    return None


def operator(source: str, symbol: str, left: tuple[int, int],
             right: tuple[int, int]) -> ExpressionError:  # fmt: skip
    """The error for an operator a formula has no use for, at the operator: `symbol` as
    written, between the operands spanning `left` and `right` ((start, end) offsets)."""
    at = source.find(symbol, left[1], right[0])
    at = left[0] if at < 0 else at
    if symbol == "^":
        power = f"{source[left[0]:left[1]]}**{source[right[0]:right[1]]}"
        return ExpressionError("use ** for powers: ^ is not a power here", at,
                               f"write {power}" if len(power) <= 40 else "e.g. u**2")
    return ExpressionError(f"the operator {symbol} is not allowed", at,
                           "numbers, u, v, pi, e, + - * / **, parentheses and functions")
