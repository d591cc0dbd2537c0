"""Reading YAML safely into a node tree that keeps every value's line and column.

PyYAML's composer gives nodes with marks, which the loader needs to say where a mistake is.
This module adds what plain `yaml.safe_load` lacks: duplicate keys are reported (PyYAML keeps
the last one silently), oversized files and alias bombs are refused before they are expanded,
and `config.overrides` grafts `--set KEY.PATH=VALUE` values onto the tree so they are validated
the same way as the file.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

MAX_FILE_BYTES = 1_000_000
MAX_NODES = 100_000  # values repeated through aliases; a real scene has a few hundred
MAX_NESTING = 100  # mappings and lists inside each other; objects nest 32 deep, 2 levels each

# YAML's line breaks (PyYAML's reader counts each, and CR LF as one).
_LINE_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")


class Loader(yaml.SafeLoader):
    """PyYAML's safe loader, except that `1e-3` and `2.5e3` are numbers, as in YAML 1.2.

    YAML 1.1 (PyYAML) reads a float only with a dot and a signed exponent (`1.0e-3`), so a
    student's `quadratic: 1e-3` would be the string '1e-3' and get "expected a number".
    """


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


@dataclass(frozen=True)
class Place:
    """Where a node came from: 1-based line and column in `file`."""

    file: str
    line: int | None
    column: int | None


class TreeError(Exception):
    """A problem that stops reading: the file as a whole cannot be used."""

    def __init__(self, place: Place, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.place, self.message, self.hint = place, message, hint


def place_of(node: Node, file: str) -> Place:
    mark = node.start_mark
    name = getattr(mark, "name", None)
    if isinstance(name, str) and name.startswith("--set"):
        # a value from the command line is placed at its option: a line and column within
        # a one-line value would say nothing more
        return Place(name, None, None)
    return Place(file, mark.line + 1, mark.column + 1)


def compose(text: str, file: str) -> Node | None:
    """The YAML node tree of `text` (None for an empty document), refused when too large."""
    size = len(text.encode("utf-8", errors="replace"))
    if size > MAX_FILE_BYTES:
        raise TreeError(
            Place(file, None, None),
            f"file is {size:,} bytes, over the {MAX_FILE_BYTES:,}-byte limit for a scene",
            "a scene is a few kilobytes; is this the right file?",
        )
    try:
        root = yaml.compose(text, Loader=Loader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        hint = _syntax_hint(error)
        unclosed = "flow" in (error.context or "") and "<stream end>" in (error.problem or "")
        if unclosed and error.context_mark is not None:  # the file's end says nothing: the
            mark = error.context_mark  # bracket opened there and never closed does
            hint = "this bracket is never closed"
        place = Place(file, mark.line + 1, mark.column + 1) if mark else Place(file, None, None)
        what = error.problem or str(error)
        if error.context:
            what = f"{error.context}, {what}"
        raise TreeError(place, f"YAML syntax error: {what}", hint) from None
    except yaml.reader.ReaderError as error:  # a character YAML forbids; no mark, a position
        place = place_at(text, error.position, file)
        raise TreeError(
            place,
            f"character U+{error.character:04X} is not allowed in YAML",
            "delete it; control characters cannot appear in a YAML file",
        ) from None
    except yaml.YAMLError as error:
        raise TreeError(Place(file, None, None), f"YAML error: {error}") from None
    except RecursionError:  # the composer recurses: say where the nesting got too deep
        raise TreeError(
            too_deep(text, file), f"YAML nesting is too deep (over {MAX_NESTING} levels)",
            "a scene nests a few levels; is a bracket left open?",
        ) from None
    if isinstance(root, ScalarNode) and root.tag.endswith(":null") and not root.value:
        return None  # `---` alone, or with comments: as empty as an empty file
    if root is not None:
        check_expanded_size(root, file)
    return root


def place_at(text: str, position: int, file: str) -> Place:
    """The line and column of character `position` of `text`, counting every YAML line break
    (CR alone, as old Mac files have, included)."""
    line, start = 1, 0
    for m in _LINE_BREAK.finditer(text, 0, position):
        line, start = line + 1, m.end()
    return Place(file, line, position - start + 1)


def too_deep(text: str, file: str) -> Place:
    """Where the nesting of `text` first goes past MAX_NESTING (the scanner is iterative: it
    walks any depth), or the file's start when it does not (the stack was short for another
    reason)."""
    depth = 0
    opening = (yaml.FlowSequenceStartToken, yaml.FlowMappingStartToken,
               yaml.BlockSequenceStartToken, yaml.BlockMappingStartToken)  # fmt: skip
    closing = (yaml.FlowSequenceEndToken, yaml.FlowMappingEndToken, yaml.BlockEndToken)
    try:
        for token in yaml.scan(text, Loader=Loader):
            if isinstance(token, opening):
                depth += 1
                if depth > MAX_NESTING:
                    mark = token.start_mark
                    return Place(file, mark.line + 1, mark.column + 1)
            elif isinstance(token, closing):
                depth -= 1
    except yaml.YAMLError:
        pass
    return Place(file, None, None)


def _syntax_hint(error: yaml.MarkedYAMLError) -> str | None:
    """What the usual hand-editing mistakes behind PyYAML's messages are, in a line."""
    problem, context, opened = error.problem or "", error.context or "", error.context_mark
    if "'\\t'" in problem:
        return "YAML indents with spaces; replace the tab with spaces"
    if "mapping values are not allowed" in problem:
        return 'quote a value that has ": " in it, e.g. title: "Egg: lit"; or fix the indentation'
    if "flow" in context and opened is not None:
        return f"is the bracket at line {opened.line + 1}, column {opened.column + 1} closed?"
    if "block" in context:
        return "check this line's indentation against the lines above it"
    return None


def check_expanded_size(root: Node, file: str, what: str = "document") -> None:
    """Refuse a node graph that contains itself through an alias (`&a [*a]`, `&a {<<: *a}`)
    or whose aliases repeat more than MAX_NODES values (the 'billion laughs'): the readers walk
    it expanded. A large file without aliases is not refused here (its size is bounded).
    """
    count, stack = 0, [(root, False, 1)]
    seen: set[int] = set()  # ids of the distinct nodes: count - len(seen) values are repeats
    inside: set[int] = set()  # ids of the mappings and lists enclosing the node at hand
    while stack:
        node, leaving, depth = stack.pop()
        if leaving:
            inside.discard(id(node))
            continue
        if id(node) in inside:
            raise TreeError(
                place_of(node, file),
                f"{what} contains itself through an alias; refused",
                "an alias (*name) cannot be used inside the value its anchor (&name) names",
            )
        count += 1
        seen.add(id(node))
        if count - len(seen) > MAX_NODES:
            raise TreeError(
                place_of(root, file),
                f"{what} expands to more than {MAX_NODES:,} values through aliases; refused",
                "a scene needs no deeply nested anchors",
            )
        if isinstance(node, SequenceNode):
            children = node.value
        elif isinstance(node, MappingNode):
            children = [part for pair in node.value for part in pair]
        else:
            if isinstance(node, ScalarNode) and not node.value.isascii():
                _check_encodable(node, file)
            continue
        if depth > MAX_NESTING:
            raise TreeError(
                place_of(node, file), f"YAML nesting is too deep (over {MAX_NESTING} levels)",
                "a scene nests a few levels; is a bracket left open?",
            )
        inside.add(id(node))
        stack.append((node, True, depth))
        stack.extend((child, False, depth + 1) for child in children)


def _check_encodable(node: ScalarNode, file: str) -> None:
    """Refuse a string with a lone surrogate (`"\\ud800"`, a valid YAML escape): it is no
    text, and a window title or a terminal cannot show it (UTF-8 cannot encode it)."""
    try:
        node.value.encode("utf-8")
    except UnicodeEncodeError as error:
        code = ord(node.value[error.start])
        raise TreeError(
            place_of(node, file), f"text with a lone surrogate (U+{code:04X}) cannot be shown",
            "a \\uD800-\\uDFFF escape is half of a pair; write the character itself, "
            "or \\U0001F600 for one beyond U+FFFF",
        ) from None


def scalar(node: ScalarNode) -> object:
    """The Python value of a scalar node under YAML 1.1's safe rules (int, float, bool, ...).

    A constructor of its own each time: one shared by every load keeps, in its
    `constructed_objects`, every node it ever read (and so every file's tree), for good.
    """
    return yaml.constructor.SafeConstructor().construct_object(node)


def mapping_items(
    node: MappingNode,
    on_error: Callable[[Node, str, str], None] | None = None,
    _merging: frozenset[int] = frozenset(),
) -> list[tuple[Node, Node]]:
    """Key/value pairs with YAML merge keys (`<<: *anchor`) applied; explicit keys win, and
    among merged mappings the first to give a key.

    A merge of anything but a mapping or a list of mappings is skipped and, with `on_error`,
    reported as on_error(node, message, hint), as PyYAML would refuse it. A mapping merged
    into itself (`compose` refuses those) contributes nothing the second time.
    """
    merging = _merging | {id(node)}
    merged: list[tuple[Node, Node]] = []
    explicit: list[tuple[Node, Node]] = []
    for key, value in node.value:
        if key.tag == "tag:yaml.org,2002:merge":
            sources = value.value if isinstance(value, SequenceNode) else [value]
            for source in sources:
                if not isinstance(source, MappingNode):
                    if on_error is not None:
                        on_error(
                            source,
                            "`<<` must merge a mapping or a list of mappings",
                            "e.g. <<: *base, where &base marks a mapping",
                        )
                elif id(source) not in merging:
                    merged.extend(mapping_items(source, on_error, merging))
        else:
            explicit.append((key, value))
    # YAML's merge rule: explicit keys win over merged ones, and of the merged mappings the
    # earlier in the list wins, silently (neither is a duplicate key).
    names = {k.value for k, _ in explicit if isinstance(k, ScalarNode)}
    kept = []
    for k, v in merged:
        if isinstance(k, ScalarNode):
            if k.value in names:
                continue
            names.add(k.value)
        kept.append((k, v))
    return kept + explicit
