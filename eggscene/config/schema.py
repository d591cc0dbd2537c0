"""The scene format as a JSON Schema (draft 2020-12), generated from the field tables.

Editors with the YAML language server read it (scenes start with
`# yaml-language-server: $schema=../docs/eggscene.schema.json`) for completion, tooltips and
inline errors. It says what one key at a time can say: types, ranges, options, defaults and
unknown keys, and those of the tables' cross-field checks that JSON Schema can state
(`Table.schema_rules`: `position` or `orbit`, a directional light's keys, an even egg
resolution); the rest (`far` > `near`, unique names, a spot's axis, the budgets, the
formulas) are the loader's alone, so `eggscene check` stays the final word.
"""

from __future__ import annotations

import json
import math
from typing import Any

from eggscene.config.expression import MAX_LENGTH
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
from eggscene.scene.scene import SCENE

DIALECT = "https://json-schema.org/draft/2020-12/schema"


def schema() -> dict[str, Any]:
    """The JSON Schema of a scene file, as a JSON-ready dict."""
    defs: dict[str, Any] = {}
    root = _table(SCENE, defs)
    return {
        "$schema": DIALECT,
        "title": "eggscene scene",
        **root,
        "$defs": dict(sorted(defs.items())),
    }


def schema_text() -> str:
    """`schema()` as the text of docs/eggscene.schema.json."""
    return json.dumps(schema(), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def _json_number(value: object) -> bool:
    """Whether JSON can hold `value`: no infinity nor NaN in it."""
    if isinstance(value, float):
        return math.isfinite(value)
    return all(map(_json_number, value)) if isinstance(value, list) else True


def _ref(table: Table, defs: dict[str, Any]) -> dict[str, Any]:
    if table.name not in defs:
        defs[table.name] = {}  # a placeholder first: tables may refer to themselves
        defs[table.name] = _table(table, defs)
    return {"$ref": f"#/$defs/{table.name}"}


def _table(table: Table, defs: dict[str, Any]) -> dict[str, Any]:
    properties: dict[str, Any] = {}
    branches: list[dict[str, Any]] = []
    for f in table.fields:
        properties[f.key] = _property(table, f, defs)
        if isinstance(f.kind, Variant):
            branches += _variant(f, properties, defs)
    out: dict[str, Any] = {"type": "object"}
    if table.doc:
        out["description"] = table.doc
    out["properties"] = properties
    out["additionalProperties"] = False
    required = [f.key for f in table.fields if f.required]
    if required:
        out["required"] = required
    branches += [rule for _, rule in table.schema_rules]
    if branches:
        out["allOf"] = branches
    return out


def _property(table: Table, f: Field, defs: dict[str, Any]) -> dict[str, Any]:
    out = _kind(f, defs)
    unit = f.kind.unit if isinstance(f.kind, Number) else None
    out["description"] = f"{f.doc} ({unit})" if unit else f.doc
    default = table.file_default(f)
    if default is not None and isinstance(f.kind, Number | Vector | Flag | Choice | Grid):
        out["default"] = list(default) if isinstance(default, tuple) else default
        if not _json_number(out["default"]):
            del out["default"]  # JSON has no infinity: the description and reference say it
    return out


def _number(kind: Number) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "integer" if kind.integer else "number"}
    if kind.only:
        return {**out, "enum": [_plain(x) for x in kind.only]}
    if kind.also:
        plain = Number(kind.low, kind.high, kind.low_open, kind.high_open, kind.integer)
        return {"anyOf": [_number(plain), *({"const": _plain(x)} for x in kind.also)]}
    if kind.low > -math.inf:
        out["exclusiveMinimum" if kind.low_open else "minimum"] = _plain(kind.low)
    if kind.high < math.inf:
        out["exclusiveMaximum" if kind.high_open else "maximum"] = _plain(kind.high)
    if kind.nonzero:
        out["not"] = {"const": 0}
    return out


def _vector(kind: Vector) -> dict[str, Any]:
    out: dict[str, Any] = {
        "type": "array",
        "items": _number(kind.item),
        "minItems": kind.count,
        "maxItems": kind.count,
    }
    if kind.nonzero:
        out["contains"] = {"not": {"const": 0}}
    return out


def _kind(f: Field, defs: dict[str, Any]) -> dict[str, Any]:
    kind = f.kind
    if isinstance(kind, Number):
        return _number(kind)
    if isinstance(kind, Vector):
        return _vector(kind)
    if isinstance(kind, Flag):
        return {"type": "boolean"}
    if isinstance(kind, Text):
        return {"type": "string", "minLength": 1, "pattern": r"\S"}
    if isinstance(kind, Choice | Variant):
        return {"enum": list(kind.options)}
    if isinstance(kind, Section):
        return _ref(kind.table(), defs)
    if isinstance(kind, Items):
        out = {"type": "array", "items": _ref(kind.table(), defs)}
        if kind.max_items is not None:
            out["maxItems"] = kind.max_items
        return out
    if isinstance(kind, NamedMap):
        return {"type": "object", "additionalProperties": _ref(kind.table(), defs)}
    if isinstance(kind, Reference):
        return {"anyOf": [{"type": "string", "minLength": 1}, _ref(kind.table(), defs)]}
    if isinstance(kind, Scale):
        nonzero = Number(nonzero=True)
        return {"anyOf": [_number(nonzero), _vector(Vector(3, nonzero))]}
    if isinstance(kind, Expression):
        text = {"type": "string", "minLength": 1, "maxLength": MAX_LENGTH, "pattern": r"\S"}
        if kind.count == 1:
            return {"anyOf": [text, {"type": "number"}]}
        return {"type": "array", "items": text, "minItems": kind.count, "maxItems": kind.count}
    if isinstance(kind, Grid):
        steps = {"type": "integer", "minimum": kind.low, "maximum": kind.high}
        return {"anyOf": [steps, {"type": "array", "items": steps, "minItems": 2,
                                  "maxItems": 2}]}  # fmt: skip
    raise TypeError(f"{f.key}: no schema for {kind!r}")


def _variant(f: Field, properties: dict[str, Any], defs: dict[str, Any]) -> list[dict]:
    """Each option's own keys, with their ranges, only beside that option; none of them
    without the key."""
    kind = f.kind
    assert isinstance(kind, Variant)
    tables = {name: make() for name, make in kind.tables.items()}
    own = [k for t in tables.values() for k in t.keys if k not in properties]
    own = list(dict.fromkeys(own))
    for key in own:  # the description here; each option's range in its branch
        first = next(t for t in tables.values() if key in t.keys)
        properties[key] = {"description": first.field(key).doc}
    branches = [
        {
            "if": {"not": {"required": [f.key]}},
            "then": {"properties": {key: False for key in own}},
        }
    ]
    for name, table in tables.items():
        then: dict[str, Any] = {
            "properties": {
                **{g.key: _property(table, g, defs) for g in table.fields},
                **{key: False for key in own if key not in table.keys},
            }
        }
        if table.schema_rules:
            then["allOf"] = [rule for _, rule in table.schema_rules]
        branches.append(
            {"if": {"properties": {f.key: {"const": name}}, "required": [f.key]}, "then": then}
        )
    return branches


def _plain(x: float) -> int | float:
    return int(x) if float(x).is_integer() else x
