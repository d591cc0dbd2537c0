"""Generic readers for YAML nodes: each checks one kind of value and reports where it is wrong.

The scene loader is built from these. A reader never raises: it records a `Problem` with the
node's line and column and returns the default, so one pass finds every mistake in a file.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Sequence

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from eggscene.config import yamltree
from eggscene.errors import Problem

NUMBER_HINT = "a plain number such as 0.5, without quotes"
TOO_LARGE = "an integer too large for a float"


def _mapping_hint(node: Node | None) -> str:
    if isinstance(node, ScalarNode) and ":" in node.value:
        return "put a space after each ':' (key: value)"
    return "key: value pairs, indented under this key"


class _Missing:
    def __repr__(self) -> str:
        return "<missing>"


MISSING = _Missing()


def close_match(word: str, choices: Sequence[str]) -> str | None:
    match = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"did you mean {match[0]!r}?" if match else None


# Names compared by difflib in one load: each comparison costs microseconds, and thousands of
# near-miss names against thousands of defined ones would take minutes. Past the budget, hints list
# names instead (only the first problems are shown anyway).
SUGGESTION_BUDGET = 100_000


class Validator:
    """Reads values out of a node tree, collecting problems instead of raising."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.problems: list[Problem] = []
        self.warnings: list[Problem] = []
        self._comparisons_left = SUGGESTION_BUDGET

    def suggest(self, word: str, choices: Sequence[str]) -> str | None:
        """`close_match`, while this load's budget of comparisons lasts; then None."""
        if len(choices) > self._comparisons_left:
            return None
        self._comparisons_left -= len(choices)
        return close_match(word, choices)

    # --- reporting -------------------------------------------------------------------------

    def error(self, node: Node | None, path: str, message: str, hint: str | None = None) -> None:
        if node is None:
            self.problems.append(Problem(self.file, None, None, path, message, hint))
            return
        place = yamltree.place_of(node, self.file)
        self.problems.append(Problem(place.file, place.line, place.column, path, message, hint))

    def warn(self, node: Node | None, path: str, message: str, hint: str | None = None) -> None:
        """A located warning: the scene loads, `check --strict` refuses it."""
        place = yamltree.place_of(node, self.file) if node is not None else None
        line, column = (place.line, place.column) if place else (None, None)
        self.warnings.append(Problem(place.file if place else self.file, line, column, path,
                                     message, hint))  # fmt: skip

    def merge_error(self, path: str) -> Callable[[Node, str, str], None]:
        """What `yamltree.mapping_items` calls with a bad `<<` in the mapping at `path`."""
        where = f"{path}.<<" if path else "<<"
        return lambda node, message, hint: self.error(node, where, message, hint)

    # --- generic readers -------------------------------------------------------------------

    def mapping(self, node: Node, path: str, keys: Sequence[str]) -> dict[str, Node] | None:
        """The entries of a mapping node, after reporting duplicate and unknown keys."""
        if not isinstance(node, MappingNode):
            self.error(
                node,
                path,
                f"expected a mapping with keys {', '.join(keys)}, got {describe(node)}",
                _mapping_hint(node),
            )
            return None
        seen: dict[str, Node] = {}
        for key, value in yamltree.mapping_items(node, self.merge_error(path)):
            if not isinstance(key, ScalarNode):
                self.error(key, path, "a key must be a plain name", "e.g. color: [1, 1, 1]")
                continue
            k = key.value
            where = f"{path}.{k}" if path else k
            if k in seen:
                first = yamltree.place_of(seen[k], self.file)
                self.error(
                    key,
                    where,
                    "duplicate key",
                    f"first given at line {first.line}; YAML would keep only the last",
                )
            elif k not in keys:
                self.error(
                    key,
                    where,
                    "unknown key",
                    self.suggest(k, keys) or f"known keys here: {', '.join(keys)}",
                )
            seen[k] = value
        return {k: v for k, v in seen.items() if k in keys}

    def value(self, node: Node | None) -> object:
        if node is None:
            return MISSING
        if isinstance(node, ScalarNode):
            try:
                return yamltree.scalar(node)
            except Exception:  # an unknown or malformed tag: report as a type error
                return node
        return node

    def number(
        self,
        node: Node | None,
        path: str,
        default: float,
        *,
        low: float = -math.inf,
        high: float = math.inf,
        low_open: bool = False,
        high_open: bool = False,
        integer: bool = False,
    ) -> float:
        v = self.value(node)
        if v is MISSING:
            return default
        kind = "an integer" if integer else "a number"
        if too_large(node, v):
            self.error(node, path, f"expected a finite number, got {TOO_LARGE}",
                       "numbers must lie between -1.8e308 and 1.8e308")  # fmt: skip
            return default
        if isinstance(v, bool) or not isinstance(v, int | float):
            hint = "a whole number such as 64, without quotes" if integer else NUMBER_HINT
            self.error(node, path, f"expected {kind}, got {describe(node)}", hint)
            return default
        if not math.isfinite(v):
            self.error(node, path, f"expected a finite number, got {v}",
                       "NaN and infinity are not allowed")  # fmt: skip
            return default
        if integer and isinstance(v, float) and not v.is_integer():
            self.error(node, path, f"expected {kind}, got {describe(node)}", "a whole number")
            return default
        too_low = v <= low if low_open else v < low
        too_high = v >= high if high_open else v > high
        if too_low or too_high:
            self.error(
                node,
                path,
                f"{fmt(v)} is out of range",
                range_hint(low, high, low_open, high_open),
            )
            return default
        return int(v) if integer else float(v)

    def boolean(self, node: Node | None, path: str, default: bool) -> bool:
        v = self.value(node)
        if v is MISSING:
            return default
        if not isinstance(v, bool):
            self.error(node, path, f"expected true or false, got {describe(node)}",
                       "write true or false, without quotes")  # fmt: skip
            return default
        return v

    def text(self, node: Node | None, path: str, default: str | None) -> str | None:
        v = self.value(node)
        if v is MISSING:
            return default
        if not isinstance(v, str) or not v.strip():
            hint = _quote_hint(node) or 'e.g. "Egg lit by two lights"'
            self.error(node, path, f"expected a non-empty string, got {describe(node)}", hint)
            return default
        return v

    def choice(self, node: Node | None, path: str, choices: Sequence[str], default: str) -> str:
        v = self.value(node)
        if v is MISSING:
            return default
        if not isinstance(v, str) or v not in choices:
            hint = (
                self.suggest(v, choices) if isinstance(v, str) else _quote_hint(node)
            ) or f"one of: {', '.join(choices)}"
            self.error(node, path, f"{describe(node)} is not allowed", hint)
            return default
        return v

    def numbers(
        self,
        node: Node | None,
        path: str,
        count: int,
        default: tuple | None,
        example: tuple | None = None,
        **limits: float | bool,
    ) -> tuple | None:
        """A list of `count` numbers, each within `limits`; `default` if any is wrong."""
        if node is None:
            return default
        if not isinstance(node, SequenceNode) or len(node.value) != count:
            shown = _numbers_in(node, count) or (
                ", ".join(fmt(x) for x in example) if example else ", ".join(["0.5"] * count)
            )
            self.error(node, path, f"expected a list of {count} numbers, got {describe(node)}",
                       f"e.g. [{shown}]")  # fmt: skip
            return default
        found = len(self.problems)
        values = tuple(
            self.number(item, f"{path}[{i}]", None, **limits) for i, item in enumerate(node.value)
        )
        # One bad item gives the whole default: a mix of the file's and the default's items
        # (eye [0, 0, 0] from [x, 0, 0]) would raise problems the file does not have.
        return default if len(self.problems) > found else values

    def items(self, node: Node | None, path: str) -> list[tuple[str, Node]]:
        if node is None:
            return []
        v = self.value(node)
        if v is None:
            return []
        if not isinstance(node, SequenceNode):
            self.error(node, path, f"expected a list, got {describe(node)}",
                       "each item on its own line after '- ' (a dash and a space)")  # fmt: skip
            return []
        return [(f"{path}[{i}]", item) for i, item in enumerate(node.value)]

    def unique(
        self, names: dict[str, str], name: str, node: Node | None, path: str, what: str
    ) -> None:
        if name in names:
            self.error(node, path, f"{what} name {name!r} is used twice", f"also at {names[name]}")
        else:
            names[name] = path



_DECIMAL = re.compile(r"[-+]?[0-9][0-9_]*")


def too_large(node: Node | None, v: object) -> bool:
    """Whether `v`, the value of `node`, is an integer that no float can hold.

    Python reads at most 4300 decimal digits into an int; past that `v` is the node itself.
    """
    if isinstance(v, int) and not isinstance(v, bool):
        try:
            float(v)
        except OverflowError:
            return True
        return False
    return (
        isinstance(node, ScalarNode)
        and v is node
        and node.tag == "tag:yaml.org,2002:int"
        and len(node.value) > 309
        and _DECIMAL.fullmatch(node.value) is not None
    )


def describe(node: Node | None) -> str:
    if isinstance(node, MappingNode):
        return "a mapping"
    if isinstance(node, SequenceNode):
        return f"a list of {len(node.value)}"
    if isinstance(node, ScalarNode):
        try:
            v = yamltree.scalar(node)
        except Exception:
            v = node
        if too_large(node, v):  # and perhaps too long to print
            return TOO_LARGE
        if v is node:
            return f"{node.tag} {node.value!r}"
        if v is None:
            return "nothing (null)"
        if isinstance(v, bool):
            if node.value.lower() not in ("true", "false"):  # YAML 1.1: on, off, yes, no, y, n
                return f"{node.value} (which YAML reads as the boolean {str(v).lower()})"
            return f"{str(v).lower()} (a boolean)"
        if isinstance(v, int | float):
            return f"{fmt(v)} (a number)"
        return repr(v)
    return "nothing"


def _numbers_in(node: Node | None, count: int) -> str | None:
    """The numbers of a scalar such as `800x600` or `1 0 0`, as a list would hold them, when
    there are `count` of them."""
    if not isinstance(node, ScalarNode):
        return None
    found = re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", node.value)
    rest = re.sub(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", "", node.value)
    if len(found) == count and re.fullmatch(r"[\sx×,;*()\[\]]*", rest):
        return ", ".join(found)
    return None


def _quote_hint(node: Node | None) -> str | None:
    """For a plain word YAML 1.1 reads as a boolean (`on`, `no`): say how to keep it a word."""
    if isinstance(node, ScalarNode) and node.style is None and node.tag.endswith(":bool"):
        if node.value.lower() not in ("true", "false"):
            return f'quote it to keep it a word: "{node.value}"'
    return None


def fmt(v: float) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def range_hint(low: float, high: float, low_open: bool, high_open: bool) -> str:
    parts = []
    if low > -math.inf:
        parts.append(f"{'>' if low_open else '>='} {fmt(low)}")
    if high < math.inf:
        parts.append(f"{'<' if high_open else '<='} {fmt(high)}")
    return "must be " + " and ".join(parts)


def given_names(node: Node | None, nested: str | None = None) -> set[str]:
    """Every `name` the file gives the items of the list `node` (and, with `nested`, of the
    lists under that key, at any depth)."""
    names: set[str] = set()
    stack, seen = [node], set()  # seen: ids of the lists read; an alias may repeat one
    while stack:
        items = stack.pop()
        if not isinstance(items, SequenceNode) or id(items) in seen:
            continue
        seen.add(id(items))
        for item in items.value:
            if not isinstance(item, MappingNode):
                continue
            for key, value in yamltree.mapping_items(item):
                if key.value == "name" and isinstance(value, ScalarNode):
                    names.add(value.value)
                elif nested is not None and key.value == nested:
                    stack.append(value)
    return names
