"""Field tables: each scene concept's keys, written once beside its dataclass.

A `Table` lists a concept's `Field`s: the YAML key, the kind of value (with its range or its
options), the default (taken from the dataclass unless the field gives one), a one-line doc
and the hint for its errors; and the concept's cross-field `check` (`position` vs `orbit`,
`far` > `near`). `eggscene.config.walker` reads YAML by these tables, and
`eggscene.config.schema` and `eggscene.config.markdown` generate the JSON Schema and
`docs/scene-format.md` from them: a new key is one `Field` here, and everything else follows.

Values in the dataclasses are in the code's units (radians); a field whose `Number.unit` is
degrees is read from the file in degrees and shown in the docs in degrees.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol


@dataclass(frozen=True)
class Number:
    """A finite number in a range (`low` / `high`, each closed unless `*_open`), or, with
    `only`, one of those values."""

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    nonzero: bool = False
    unit: str | None = None  # "degrees" or "degrees per second": radians in the dataclass
    also: tuple[float, ...] = ()  # values allowed outside the range (a spot's cutoff of 180)
    only: tuple[int, ...] = ()  # the only values allowed, if any (window.samples: 0, 2, 4, 8)

    @property
    def degrees(self) -> bool:
        return self.unit is not None and self.unit.startswith("degrees")


@dataclass(frozen=True)
class Vector:
    """A list of exactly `count` numbers, each an `item`; `colour`: RGB (warned about when it
    looks like 0-255); `nonzero`: not all zero (an axis)."""

    count: int
    item: Number = Number()
    colour: bool = False
    nonzero: bool = False
    names: str = ""  # what its items are, for the reference: "[from, to]", "[w, h]"


@dataclass(frozen=True)
class Flag:
    """true or false."""


@dataclass(frozen=True)
class Text:
    """A non-empty string."""


@dataclass(frozen=True)
class Expression:
    """A formula in u and v as a string (`eggscene.expression`), or a list of
    `count` of them; checked while reading, each problem at its character."""

    count: int = 1


@dataclass(frozen=True)
class Grid:
    """A number of steps N (both directions), or [nu, nv]: integers in low..high."""

    low: int
    high: int


@dataclass(frozen=True)
class Choice:
    """One of `options`."""

    options: tuple[str, ...]


@dataclass(frozen=True)
class Section:
    """A nested mapping read by another concept's table (`table()`, late-bound so that tables
    may refer to each other)."""

    table: Callable[[], Table]


@dataclass(frozen=True)
class Items:
    """A list of mappings, each read by `table()`; at most `max_items`. Their `name`s are
    unique within `scope` (a list and the lists nested in it share one scope), and items
    without a name get `table().auto_name(values)` and a number. `max_depth` limits how deep
    lists of the same table nest (the scene graph's children)."""

    table: Callable[[], Table]
    scope: str
    max_items: int | None = None
    max_depth: int | None = None


@dataclass(frozen=True)
class NamedMap:
    """A mapping from names to mappings read by `table()`; each value's `name` is its key."""

    table: Callable[[], Table]


@dataclass(frozen=True)
class Reference:
    """A name from the scene's `NamedMap` at `section`, or an inline mapping of its table."""

    section: str
    table: Callable[[], Table]


@dataclass(frozen=True)
class Scale:
    """One number (uniform) or three, none of them zero."""


@dataclass(frozen=True)
class Variant:
    """One of `tables`' names; the chosen table's keys are read from the same mapping and
    built into that table's dataclass, with `kind` set to the name (an object's shape)."""

    tables: Mapping[str, Callable[[], Table]]

    @property
    def options(self) -> tuple[str, ...]:
        return tuple(self.tables)


Kind = (
    Number | Vector | Flag | Text | Choice | Section | Items | NamedMap | Reference | Scale
) | Variant | Expression | Grid


class _FromDataclass:
    def __repr__(self) -> str:
        return "<the dataclass's default>"


FROM_DATACLASS: Any = _FromDataclass()


@dataclass(frozen=True)
class Field:
    """One key of a concept.

    Attributes
    ----------
    key : the YAML key
    kind : what its value is
    doc : one line for the reference, the schema's description and editors' tooltips
    attr : the dataclass attribute it fills; "" for the same name as `key`, None for a key
        that only the table's `check` reads (a light's `color`)
    default : in the dataclass's units; `FROM_DATACLASS` takes the dataclass's own
    required : a missing key is an error
    hint : the hint for its value errors, where the kind's own would say less
    example : a value for hints and the reference, in the file's units (default: the default)
    """

    key: str
    kind: Kind
    doc: str
    attr: str | None = ""
    default: Any = FROM_DATACLASS
    required: bool = False
    hint: str | None = None
    example: Any = None

    @property
    def name(self) -> str | None:
        """The dataclass attribute, or None."""
        return self.key if self.attr == "" else self.attr


class Checks(Protocol):
    """What a table's cross-field `check` is given (by `eggscene.config.walker`).

    `values` maps attribute names to the values read (defaults where a key is missing or
    wrong); a check may change them, or add attributes no key fills, before the dataclass is
    built from them.
    """

    values: dict[str, Any]
    path: str
    directory: Path  # the files the scene names are relative to it (the scene file's folder)

    def given(self, key: str) -> bool:
        """Whether the file gives `key` in this mapping (with a value that could be read)."""
        ...

    def error(self, key: str | None, message: str, hint: str | None = None) -> None:
        """Report a problem at `key`'s value (None: at the mapping itself)."""
        ...

    def warn(self, key: str | None, message: str, hint: str | None = None) -> None:
        """Report a warning at `key`'s value: the scene still loads."""
        ...

    def error_in(self, key: str, item: int | None, offset: int, message: str,
                 hint: str | None = None) -> None:  # fmt: skip
        """Report a problem at character `offset` of the formula that is `key`'s value (or
        item `item` of its list), where the file has that character."""
        ...

    def section(self, key: str) -> Any:
        """The scene's top-level `key` as read so far (sections are read in the scene
        table's order: `lighting` before `objects`), or None."""
        ...

    def claim(self, what: str, value: str, key: str) -> None:
        """Claim `value` of `what` (e.g. a mouse button) for `key` in the whole scene; a
        second claim is an error that names the first."""
        ...


@dataclass(frozen=True)
class Table:
    """A concept's fields, the dataclass they build and the checks between them.

    Attributes
    ----------
    name : what the concept is called in messages, the schema's $defs and the reference
    cls : the frozen dataclass the fields build
    fields : in reading (and documentation) order
    doc : a paragraph for the reference
    check : cross-field checks, run after every field is read
    auto_name : the name prefix for an item of an `Items` list that has no `name`
    schema_rules : those of `check`'s rules that JSON Schema can say, each (what it says,
        the schema fragment that says it), for an editor; the reference lists them, and
        tests/unit/test_config_schema.py holds each to `check`
    """

    name: str
    cls: type
    fields: tuple[Field, ...]
    doc: str = ""
    check: Callable[[Checks], None] | None = None
    auto_name: Callable[[dict[str, Any]], str] | None = None
    schema_rules: tuple[tuple[str, dict[str, Any]], ...] = ()

    def __post_init__(self) -> None:
        attrs = {f.name for f in dataclasses.fields(self.cls)}
        for f in self.fields:
            if f.name is not None and f.name not in attrs:
                raise TypeError(f"{self.name}.{f.key}: {self.cls.__name__} has no {f.name!r}")

    @property
    def keys(self) -> tuple[str, ...]:
        """The keys a mapping of this concept may have (a `Variant`'s tables' keys too)."""
        keys = [f.key for f in self.fields]
        for f in self.fields:
            if isinstance(f.kind, Variant):
                for table in f.kind.tables.values():
                    keys += [k for k in table().keys if k not in keys]
        return tuple(keys)

    def field(self, key: str) -> Field:
        return next(f for f in self.fields if f.key == key)

    def default(self, f: Field) -> Any:
        """`f`'s default in the dataclass's units."""
        if f.default is not FROM_DATACLASS or f.name is None:
            return None if f.default is FROM_DATACLASS else f.default
        spec = next(d for d in dataclasses.fields(self.cls) if d.name == f.name)
        if spec.default is not dataclasses.MISSING:
            return spec.default
        if spec.default_factory is not dataclasses.MISSING:
            return spec.default_factory()
        return None

    def file_default(self, f: Field) -> Any:
        """`f`'s default as a file would write it (degrees for angles)."""
        value = self.default(f)
        if isinstance(f.kind, Number) and f.kind.degrees and isinstance(value, float):
            return round(math.degrees(value), 12)
        return value


VEC3 = Vector(3)
AXIS = Vector(3, nonzero=True)
COLOUR = Vector(3, Number(low=0.0), colour=True)
UNIT_COLOUR = Vector(3, Number(low=0.0, high=1.0), colour=True)
DEGREES = Number(unit="degrees")
