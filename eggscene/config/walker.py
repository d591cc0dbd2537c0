"""The one walker: reads a YAML node tree into a `Scene` by the concepts' field tables.

Every key of every mapping is checked against its table (`eggscene.scene.fields`): unknown
and duplicate keys, each value by its kind (the typed readers of `eggscene.config.readers`),
then the table's cross-field check. Nothing is raised: problems and warnings are collected
with their places, and a value that cannot be read takes its default so that one pass finds
every mistake. What one mapping cannot know (unique names, one binding per button, the named
materials an object refers to) lives in this walker, one per load.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from eggscene.config import formulas, yamltree
from eggscene.config.budget import MeshBudget
from eggscene.config.readers import Validator, describe, fmt, given_names
from eggscene.errors import Problem, listing
from eggscene.scene import Scene
from eggscene.scene.fields import (
    Choice,
    Expression,
    Field,
    Flag,
    Grid,
    Items,
    NamedMap,
    Number,
    Reference,
    Scale,
    Section,
    Table,
    Text,
    Variant,
    Vector,
)
from eggscene.scene.output import Output, srgb_decode
from eggscene.scene.scene import NEEDS, SCENE
from eggscene.scene.shape import Shape

# Radian values people type for common angles (to 4 digits), which in a degrees field are
# almost certainly a mistake: 1.5708 degrees is not a right angle.
RADIAN_LOOKALIKES = {0.7854: 45, 1.5708: 90, 3.1416: 180, 6.2832: 360}


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _made_by_override(node: Node) -> bool:
    """Whether `node` was made by a `--set` (its place is the override's, `overrides.label`),
    not read from the file."""
    return str(getattr(node.start_mark, "name", "")).startswith("--set ")


class _Checks:
    """What a table's check sees of one mapping (`eggscene.scene.fields.Checks`)."""

    def __init__(self, walker: Walker, node: Node, m: dict[str, Node], path: str) -> None:
        self.walker, self.node, self.m, self.path = walker, node, m, path
        self.values: dict[str, Any] = {}
        self.directory = walker.directory

    def given(self, key: str) -> bool:
        return key in self.m

    def _at(self, key: str | None) -> tuple[Node, str]:
        if key is None:
            return self.node, self.path
        return self.m.get(key, self.node), _join(self.path, key)

    def error(self, key: str | None, message: str, hint: str | None = None) -> None:
        self.walker.r.error(*self._at(key), message, hint)

    def warn(self, key: str | None, message: str, hint: str | None = None) -> None:
        self.walker.r.warn(*self._at(key), message, hint)

    def error_in(self, key: str, item: int | None, offset: int, message: str,
                 hint: str | None = None) -> None:  # fmt: skip
        node, path = self._at(key)
        if item is not None and isinstance(node, SequenceNode) and item < len(node.value):
            node, path = node.value[item], f"{path}[{item}]"
        if not isinstance(node, ScalarNode):
            self.walker.r.error(node, path, message, hint)
            return
        r = self.walker.r
        line, column = formulas.place_in(node, offset, r.file)
        r.problems.append(Problem(yamltree.place_of(node, r.file).file, line, column, path,
                                  message, hint))  # fmt: skip

    def section(self, key: str) -> Any:
        return self.walker.top.get(key)

    def claim(self, what: str, value: str, key: str) -> None:
        node, path = self._at(key)
        first = self.walker.claims.setdefault((what, value), path)
        if first != path:
            self.walker.r.error(node, path, f"the {value} {what} is already bound",
                                f"by {first}; one control per {what}")


class Walker:
    """Reads one file's node tree by the tables; `problems` and `warnings` say what it found."""

    def __init__(self, file: str, source: Path | None = None) -> None:
        self.r = Validator(file)
        # where the files a scene names (a mesh's `file`) are: beside the scene file, or in
        # the working directory for a scene without one (standard input)
        self.directory = source.parent if source is not None else Path()
        self.claims: dict[tuple[str, str], str] = {}  # (what, value) -> key path of the claim
        self.names: dict[str, dict[str, str]] = {}  # scope -> item name -> its key path
        self.given_names: dict[str, set[str]] = {}  # scope -> every name the file gives
        self.named: dict[str, dict[str, Any]] = {}  # NamedMap key -> name -> value
        self.depth: dict[str, int] = {}  # table name -> Items of it open now
        self.top: dict[str, Any] = {}  # the outermost mapping's values, as they are read
        # (scope, prefix) -> the number after the last automatic name: every number below it
        # is taken, and stays taken, so the search for a free one starts there (from 0 each
        # time, tens of thousands of unnamed objects would be quadratic)
        self.next_number: dict[tuple[str, str], int] = {}
        self.budget = MeshBudget()  # the vertices the scene's distinct shapes build

    @property
    def problems(self) -> list:
        return self.r.problems

    @property
    def warnings(self) -> list:
        return self.r.warnings

    def scene(self, root: Node | None, default_title: str, source: Path | None) -> Scene:
        """The scene in `root` (the document's node; None for an empty one)."""
        empty = Scene(title=default_title, source=source)
        if root is None:
            self.r.error(None, "", "file is empty", NEEDS)
            return empty
        scene = self.table(SCENE, root, "", {"title": default_title})
        if scene is None:
            return empty
        return dataclasses.replace(scene, source=source, warnings=tuple(self.r.warnings))

    # --- mappings ------------------------------------------------------------------------

    def table(
        self, table: Table, node: Node, path: str, defaults: dict[str, Any] | None = None,
        scope: str | None = None,
    ) -> Any:
        """The dataclass `table` builds from the mapping `node`, or None if it is no mapping
        or lacks a required key."""
        m = self.r.mapping(node, path, table.keys)
        if m is None:
            return None
        return self.build(table, node, m, path, defaults or {}, scope)

    def build(
        self, table: Table, node: Node, m: dict[str, Node], path: str,
        defaults: dict[str, Any], scope: str | None = None,
    ) -> Any:
        c = _Checks(self, node, m, path)
        if not path:  # the document itself: later sections' checks may look at earlier ones
            self.top = c.values
        c.values.update(defaults)  # field defaults, and attributes no field fills (a name)
        fields = [f for f in table.fields if not isinstance(f.kind, Items)]
        lists = [f for f in table.fields if isinstance(f.kind, Items)]
        missing = False
        for f in fields:
            c.values[f.name or f.key] = value = self.field(table, f, node, m, path, defaults)
            missing |= f.required and value is None
        if scope is not None:  # an item of a list: its name before its children's
            self.name_item(table, c, scope)
        for f in lists:
            c.values[f.name or f.key] = self.field(table, f, node, m, path, defaults)
        if table.check is not None:
            table.check(c)
        if missing:
            return None
        attrs = {f.name for f in dataclasses.fields(table.cls)}
        return table.cls(**{k: v for k, v in c.values.items() if k in attrs})

    def field(
        self, table: Table, f: Field, node: Node, m: dict[str, Node], path: str,
        defaults: dict[str, Any],
    ) -> Any:
        default = defaults.get(f.key, table.default(f))
        at = _join(path, f.key)
        if isinstance(f.kind, Variant):
            return self.variant(f, node, m, path)
        if f.key not in m:
            if f.required:
                options = f", one of: {', '.join(f.kind.options)}" if isinstance(
                    f.kind, Choice) else ""
                self.r.error(node, at, "missing key", (f.hint or f.doc) + options)
            return default
        value = self.value(f, m[f.key], at, default)
        return default if value is None else value

    def name_item(self, table: Table, c: _Checks, scope: str) -> None:
        names = self.names.setdefault(scope, {})
        name = c.values.get("name")
        if name is None:
            prefix = table.auto_name(c.values) if table.auto_name else table.name
            n = max(len(names), self.next_number.get((scope, prefix), 0))
            while f"{prefix}{n}" in names or f"{prefix}{n}" in self.given_names[scope]:
                n += 1
            self.next_number[scope, prefix] = n + 1
            c.values["name"] = name = f"{prefix}{n}"
            names[name] = "(automatic)"
        else:
            self.r.unique(names, name, c.m.get("name"), _join(c.path, "name"), table.name)

    # --- values by kind --------------------------------------------------------------------

    def value(self, f: Field, node: Node, path: str, default: Any) -> Any:
        """`node`'s value for field `f`, or None where it is wrong (reported)."""
        kind = f.kind
        r = self.r
        if isinstance(kind, Number):
            return self.number(kind, f, node, path)
        if isinstance(kind, Vector):
            return self.vector(kind, f, node, path, default)
        if isinstance(kind, Flag):
            return r.boolean(node, path, None)
        if isinstance(kind, Text):
            return r.text(node, path, None)
        if isinstance(kind, Choice):
            return r.choice(node, path, kind.options, None)
        if isinstance(kind, Section):
            if _is_null(node):
                return default
            return self.table(kind.table(), node, path)
        if isinstance(kind, Items):
            return self.items(kind, node, path)
        if isinstance(kind, NamedMap):
            return self.named_map(kind, f, node, path)
        if isinstance(kind, Reference):
            return self.reference(kind, node, path)
        if isinstance(kind, Scale):
            return self.scale(f, node, path)
        if isinstance(kind, Expression | Grid):
            return formulas.read(self.r, f, node, path)
        raise TypeError(f"{path}: no reader for {kind!r}")

    def number(self, kind: Number, f: Field, node: Node, path: str) -> float | None:
        raw = self.r.value(node)
        if kind.only and type(raw) in (int, float) and raw not in kind.only:
            self.r.error(node, path, f"{fmt(raw)} is not allowed",
                         f.hint or f"one of: {', '.join(map(str, kind.only))}")  # fmt: skip
            return None
        if kind.also and type(raw) in (int, float) and raw in kind.also:
            return math.radians(raw) if kind.degrees else float(raw)
        found = len(self.r.problems)
        v = self.r.number(
            node, path, None, low=kind.low, high=kind.high, low_open=kind.low_open,
            high_open=kind.high_open, integer=kind.integer,
        )
        if v is None:
            if kind.also and len(self.r.problems) > found and "out of range" in (
                self.r.problems[-1].message
            ):
                also = " or ".join(f"{x:g}" for x in kind.also)
                last = self.r.problems[-1]
                self.r.problems[-1] = dataclasses.replace(last, hint=f"{last.hint}, or {also}")
            return None
        if kind.nonzero and v == 0:
            self.r.error(node, path, "must not be 0", f.hint)
            return None
        if kind.degrees:
            degrees = RADIAN_LOOKALIKES.get(round(abs(v), 4))
            if degrees is not None and v != 0:
                sign = "-" if v < 0 else ""
                self.r.warn(node, path, f"{v:g} looks like radians; angles are degrees",
                            f"did you mean {sign}{degrees}?")
            return math.radians(v)
        return v

    def vector(
        self, kind: Vector, f: Field, node: Node, path: str, default: Any
    ) -> tuple | None:
        item = kind.item
        example = f.example if f.example is not None else default
        values = self.r.numbers(
            node, path, kind.count, None, example=example if isinstance(example, tuple) else None,
            low=item.low, high=item.high, low_open=item.low_open, high_open=item.high_open,
            integer=item.integer,
        )
        if values is None:
            if kind.colour and isinstance(node, SequenceNode):
                self._colour_hint(node, path)
            return None
        if kind.nonzero and all(x == 0 for x in values):
            self.r.error(node, path, f"{f.key} must not be zero", "e.g. [0, 1, 0]")
            return None
        if kind.colour and _looks_0_255([self.r.value(n) for n in node.value]):
            self.r.warn(node, path, f"{_list(values)} looks like 0-255; colours are 0..1",
                            f"e.g. {_list(tuple(round(x / 255, 3) for x in values))}")
        output = self.top.get("output")
        if kind.colour and isinstance(output, Output) and output.input_colors == "srgb":
            values = tuple(srgb_decode(x) for x in values)
        return values

    def _colour_hint(self, node: SequenceNode, path: str) -> None:
        """After a range error on a colour that looks like 0-255, say so once more."""
        raw = [self.r.value(n) for n in node.value]
        if _looks_0_255(raw):
            self.r.problems[-1] = dataclasses.replace(
                self.r.problems[-1], hint=f"colours are 0..1, not 0-255: e.g. "
                f"{_list(tuple(round(x / 255, 3) for x in raw))}",
            )

    def scale(self, f: Field, node: Node, path: str) -> tuple | None:
        if isinstance(node, SequenceNode):
            scale = self.r.numbers(node, path, 3, None)
        else:
            s = self.r.number(node, path, None)
            scale = None if s is None else (s, s, s)
        if scale is not None and any(x == 0 for x in scale):
            self.r.error(node, path, "a scale must not be zero",
                         "a zero scale flattens the object and breaks its normals")
            return None
        return scale

    def items(self, kind: Items, node: Node, path: str) -> tuple:
        entries = self.r.items(node, path)
        table = kind.table()
        if kind.max_items is not None and len(entries) > kind.max_items:
            self.r.error(node, path, f"{len(entries)} {path}, at most {kind.max_items}",
                         "OpenGL 1.x has eight lights; so does eggscene")
        if kind.scope not in self.given_names:
            nested = next((f.key for f in table.fields if isinstance(f.kind, Items)
                           and f.kind.scope == kind.scope), None)
            self.given_names[kind.scope] = given_names(node, nested=nested)
        depth = self.depth.get(table.name, 0)
        if kind.max_depth is not None and depth > kind.max_depth:
            self.r.error(node, path, f"objects nest deeper than {kind.max_depth} levels",
                         "move some children up a level")
            return ()
        self.depth[table.name] = depth + 1
        try:
            out = (self.table(table, item, p, scope=kind.scope) for p, item in entries)
            return tuple(x for x in out if x is not None)
        finally:
            self.depth[table.name] = depth

    def named_map(self, kind: NamedMap, f: Field, node: Node, path: str) -> tuple:
        out: dict[str, Any] = {}
        self.named[f.key] = out
        if _is_null(node):
            return ()
        table = kind.table()
        if not isinstance(node, MappingNode):
            self.r.error(node, path, f"expected a mapping from names to {path}, got "
                         f"{describe(node)}", "e.g. materials: {white: {diffuse: [1, 1, 1]}}")
            return ()
        seen: dict[str, Node] = {}
        items = list(yamltree.mapping_items(node, self.r.merge_error(path)))
        for key, value in items:
            name = key.value if isinstance(key, ScalarNode) else None
            if name and _made_by_override(key):  # as in a list: --set names what exists
                names = [k.value for k, _ in items
                         if isinstance(k, ScalarNode) and not _made_by_override(k)]  # fmt: skip
                self.r.error(key, _join(path, name), f"no {table.name} named {name!r}",
                             f"the file's are {listing(names)}" if names else
                             f"the file names no {table.name}s")  # fmt: skip
                continue
            if not name:
                self.r.error(key, path, f"a {table.name} name must be a plain string",
                             "e.g. white_shiny")
                continue
            if name in seen:
                first = yamltree.place_of(seen[name], self.r.file)
                self.r.error(key, _join(path, name), "duplicate key",
                             f"first given at line {first.line}; YAML would keep only the last")
                continue
            seen[name] = key
            built = self.table(table, value, _join(path, name), {"name": name})
            out[name] = built if built is not None else table.cls(name=name)
        return tuple(out.values())

    def reference(self, kind: Reference, node: Node, path: str) -> Any:
        table = kind.table()
        if isinstance(node, MappingNode):
            return self.table(table, node, path)
        name = self.r.value(node)
        if not isinstance(name, str):
            self.r.error(node, path, f"expected a {table.name} name or a mapping, got "
                         f"{describe(node)}", f"a name from {kind.section}, or e.g. "
                         "{diffuse: [1, 1, 1]}")
            return None
        defined = self.named.get(kind.section, {})
        if name not in defined:
            hint = self.r.suggest(name, list(defined)) or (
                f"defined: {listing(defined)}" if defined else f"no {kind.section} are defined"
            )
            self.r.error(node, path, f"unknown {table.name} {name!r}", hint)
            return None
        return defined[name]

    def variant(self, f: Field, node: Node, m: dict[str, Node], path: str) -> Any:
        """The chosen table's dataclass, read from the same mapping `m`; the keys of the
        tables not chosen are errors."""
        kind = f.kind
        assert isinstance(kind, Variant)
        own = {k for name in kind.options for k in kind.tables[name]().keys}
        if f.key not in m:
            options = " or ".join(f"'{f.key}: {o}'" for o in kind.options)
            for key in sorted(own & m.keys(), key=list(m).index):
                self.r.error(m[key], _join(path, key), f"only a node with a {f.key} takes this "
                             "key", f"add {options}, or move it to a child")
            return None
        chosen = self.r.choice(m[f.key], _join(path, f.key), kind.options, None)
        if chosen is None:
            return None
        table = kind.tables[chosen]()
        for key in sorted((own - set(table.keys)) & m.keys(), key=list(m).index):
            owners = [o for o in kind.options if key in kind.tables[o]().keys]
            self.r.error(m[key], _join(path, key), f"{chosen} takes no {key}",
                         f"{key} is the {' and the '.join(owners)}'s")
        shape = self.build(table, node, {k: m[k] for k in table.keys if k in m}, path,
                           {"kind": chosen})
        if isinstance(shape, Shape):
            self.budget.add(shape, node, path, self.r)
        return shape


def _looks_0_255(values: list) -> bool:
    """Whole numbers 0..255, one above 2 or most above 1: a colour written as 8-bit levels.
    Colours above 1 are allowed (an over-bright light), and [0, 0, 2] is one, not 8-bit."""
    if not values or not all(type(x) is int and 0 <= x <= 255 for x in values):
        return False
    return any(x > 2 for x in values) or sum(x > 1 for x in values) > len(values) / 2


def _is_null(node: Node) -> bool:
    return isinstance(node, ScalarNode) and node.tag == "tag:yaml.org,2002:null"


def _list(values: tuple) -> str:
    return "[" + ", ".join(f"{x:g}" for x in values) + "]"
