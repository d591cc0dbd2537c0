"""`--set KEY.PATH=VALUE` overrides: parsed as YAML and grafted onto the file's node tree, so
that they are validated exactly as the file is, and located as `--set KEY.PATH=VALUE`."""

from __future__ import annotations

import re

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from eggscene.config.yamltree import (
    MAX_NESTING,
    Loader,
    Place,
    TreeError,
    check_expanded_size,
)
from eggscene.errors import listing

_PATH_PART = re.compile(r"[^.\[\]]+|\[[0-9]+\]")
_INDEX = re.compile(r"[0-9]+")  # ASCII digits: int() also reads '٣', and isdigit() passes '²'
MAX_INDEX_DIGITS = 9  # no list in a scene has a billion items; int() refuses 4,300 digits


MAX_SHOWN = 100  # characters of a key path shown in a message


def label(number: int) -> str:
    """How the `number`th override (from 1, in command-line order) is named as a place in
    messages: `--set #2`, since its text may be long (a formula) and its key path is said
    anyway."""
    return f"--set #{number}"


def parse_override(text: str, number: int = 1) -> tuple[list[str | int], Node]:
    """`KEY.PATH=VALUE`, the `number`th --set -> (path parts, value node); list indices
    become ints."""
    label_ = label(number)
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise TreeError(Place(label_, None, None), "override must look like KEY.PATH=VALUE")
    parts: list[str | int] = []
    for part in _PATH_PART.findall(key.strip()):
        digits = part[1:-1] if part.startswith("[") else part
        if _INDEX.fullmatch(digits):
            if len(digits) > MAX_INDEX_DIGITS:
                raise TreeError(
                    Place(label_, None, None), f"index {digits[:12]}... ({len(digits)} digits) "
                    "is too large", "list items are counted from 0; or give the item's name",
                )  # fmt: skip
            parts.append(int(digits))
        else:
            parts.append(part)
    if not parts:
        raise TreeError(Place(label_, None, None), f"{key.strip()!r} names no key to set")
    try:
        loader = Loader(value)
        loader.name = label_
        node = loader.get_single_node()
        loader.dispose()
    except yaml.MarkedYAMLError as error:
        raise TreeError(
            Place(label_, None, None), f"value is not valid YAML: {error.problem}"
        ) from None
    except yaml.YAMLError as error:  # e.g. a control character (ReaderError has no mark)
        what = str(error).splitlines()[0]
        raise TreeError(Place(label_, None, None), f"value is not valid YAML: {what}") from None
    except RecursionError:
        raise TreeError(
            Place(label_, None, None), f"value nests too deep (over {MAX_NESTING} levels)",
            "a value is a number, a list or a small mapping",
        ) from None
    if node is None:
        node = ScalarNode("tag:yaml.org,2002:null", "", _mark(label_), _mark(label_))
    check_expanded_size(node, label_, "value")
    return parts, node


def _mark(label: str) -> yaml.Mark:
    return yaml.Mark(label, 0, 0, 0, None, None)


def apply_override(root: Node | None, parts: list[str | int], value: Node, label: str) -> Node:
    """Graft `value` at `parts` into the tree, creating mappings on the way; returns the root.

    A name in a list's position picks the item whose `name` is that name, so
    `lights.blue.orbit.azimuth` reaches the light called blue, and, names being unique across
    the scene, `objects.egg.normals` reaches the object called egg among any object's
    `children`. The mappings and lists on the
    way are copied, not changed: one of them may be an alias (`*p`) shared with other places,
    which must keep the file's value.
    """
    if root is None:
        root = MappingNode("tag:yaml.org,2002:map", [], _mark(label), _mark(label))
    root = _unshared(root)
    node: Node = root
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        shown = _short(".".join(str(p) for p in parts[: depth + 1]))
        if isinstance(node, SequenceNode):
            index = part if isinstance(part, int) else _index_by_name(node, part)
            if index is None and not isinstance(part, int):  # a child's name: `objects.egg`
                node, index = _nested_by_name(node, part)
            if index is None or not 0 <= index < len(node.value):
                raise TreeError(
                    Place(label, None, None),
                    f"{shown}: no item {_short(repr(part))} in this list",
                    f"it has {len(node.value)} item{'s' * (len(node.value) != 1)}"
                    + _names_hint(node),
                )
            if last:
                node.value[index] = value
            else:
                node.value[index] = _unshared(node.value[index])
            node = node.value[index]
        elif isinstance(node, MappingNode):
            key = str(part)
            for i, (k, v) in enumerate(node.value):
                if isinstance(k, ScalarNode) and k.value == key:
                    v = value if last else _unshared(v)
                    node.value[i] = (k, v)
                    node = v
                    break
            else:
                child = (
                    value
                    if last
                    else MappingNode("tag:yaml.org,2002:map", [], _mark(label), _mark(label))
                )
                node.value.append(
                    (ScalarNode("tag:yaml.org,2002:str", key, _mark(label), _mark(label)), child)
                )
                node = child
        else:
            raise TreeError(Place(label, None, None), f"{shown}: cannot go inside a plain value")
    return root


def _short(text: str) -> str:
    return text if len(text) <= MAX_SHOWN else f"{text[:MAX_SHOWN]}..."


def _unshared(node: Node) -> Node:
    """A shallow copy of a mapping or list node (its items still shared); others as they are."""
    if isinstance(node, MappingNode | SequenceNode):
        return type(node)(
            node.tag, list(node.value), node.start_mark, node.end_mark, node.flow_style
        )
    return node


def _index_by_name(node: SequenceNode, name: str) -> int | None:
    for i, item in enumerate(node.value):
        if isinstance(item, MappingNode):
            for k, v in item.value:
                if getattr(k, "value", None) == "name" and getattr(v, "value", None) == name:
                    return i
    return None


def _path_by_name(node: SequenceNode, name: str) -> list[int] | None:
    """The indices from `node` down through the items' `children` lists to the item named
    `name` (names are unique across the scene), or None."""
    for i, item in enumerate(node.value):
        children = _children(item)
        if children is not None:
            index = _index_by_name(children, name)
            if index is not None:
                return [i, index]
            deeper = _path_by_name(children, name)
            if deeper is not None:
                return [i, *deeper]
    return None


def _children(item: Node) -> SequenceNode | None:
    if isinstance(item, MappingNode):
        for k, v in item.value:
            if getattr(k, "value", None) == "children" and isinstance(v, SequenceNode):
                return v
    return None


def _nested_by_name(node: SequenceNode, name: str) -> tuple[SequenceNode, int | None]:
    """The `children` list holding the item named `name` somewhere below `node`'s items, and
    its index there (or `node` and None); the items and lists on the way are copied, as
    `apply_override` copies what it goes through."""
    path = _path_by_name(node, name)
    if path is None:
        return node, None
    for index in path[:-1]:
        item = node.value[index] = _unshared(node.value[index])
        for i, (k, v) in enumerate(item.value):
            if getattr(k, "value", None) == "children" and isinstance(v, SequenceNode):
                node = _unshared(v)
                item.value[i] = (k, node)
                break
    return node, path[-1]


def _names_hint(node: SequenceNode) -> str:
    names = _names(node)
    below = [n for item in node.value if (c := _children(item)) is not None
             for n in _all_names(c)]  # fmt: skip
    return (f", named {listing(names)}" if names else "") + (
        f"; below them {listing(below)}" if below else "")


def _names(node: SequenceNode) -> list[str]:
    return [
        v.value
        for item in node.value
        if isinstance(item, MappingNode)
        for k, v in item.value
        if getattr(k, "value", None) == "name" and isinstance(v, ScalarNode)
    ]


def _all_names(node: SequenceNode) -> list[str]:
    """The names of the items of `node` and of all their children, depth first."""
    out = []
    for item, name in zip(node.value, _names_per_item(node), strict=True):
        out += [name] if name is not None else []
        children = _children(item)
        out += _all_names(children) if children is not None else []
    return out


def _names_per_item(node: SequenceNode) -> list[str | None]:
    out = []
    for item in node.value:
        found = None
        if isinstance(item, MappingNode):
            for k, v in item.value:
                if getattr(k, "value", None) == "name" and isinstance(v, ScalarNode):
                    found = v.value
        out.append(found)
    return out
