"""docs/scene-format.md, the user's reference for every key, generated from the field tables.

`eggscene schema --markdown` prints it; a test holds the committed file to it, so the
reference cannot drift from what the loader does. Each table gives its section: its doc, a
table of keys (type, range, default, meaning), its defaults spelled out as YAML, and the rules
between its keys (the docstring of the table's check).
"""

from __future__ import annotations

import inspect
import math
import textwrap
from collections.abc import Iterator

from eggscene.config.expression import MAX_DEPTH, MAX_LENGTH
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
from eggscene.scene.formula import FORMULA
from eggscene.scene.scene import SCENE

EXAMPLE = """\
# yaml-language-server: $schema=../docs/eggscene.schema.json
title: Egg lit by two coloured lights
window: {size: [800, 800], background: [0, 0, 0]}
camera:
  eye: [0, 0, 20]
  control: {button: middle}          # drag to orbit the camera, scroll to zoom
lighting:
  model: phong                       # (R.V)^n, the exercise's formula
  shading: phong                     # per fragment
materials:
  white_shiny: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}
objects:
  - name: egg
    shape: egg
    resolution: 64
    material: white_shiny
    position: [0, -5, 0]
lights:
  - name: blue
    color: [0, 0, 1]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    orbit: {radius: 10, azimuth: 45, elevation: 20}
    control: {button: left}          # drag with the left button to move it
  - name: yellow
    color: [1, 1, 0]
    orbit: {radius: 12, azimuth: 200, elevation: -10}
    control: {button: right}
"""

INTRO = """\
A scene is one YAML file: the material, the lights and the objects, the camera and how the
lighting formula is evaluated. Every key has a default, so a scene names only what it changes.

- **Angles are degrees** in files (and on screen); `azimuth` turns around the y axis from +x
  towards +z, `elevation` rises from the x-z plane towards +y.
- **Colours are RGB**, each component finite and >= 0, usually 0..1 (a light or material
  brighter than 1 is allowed; the picture is clamped).
- **Positions are world space**: x to the right, y up, z towards the default camera.
- Unknown keys, duplicate keys, wrong types, values out of range, NaN and infinity are errors,
  each reported with its file, line, column and key path and a hint. `eggscene check FILE`
  lists them all in one run.
- Editors with the YAML language server complete keys and show these errors as you type when
  the file starts with `# yaml-language-server: $schema=../docs/eggscene.schema.json` (the
  schema is `eggscene schema`'s output). A scene outside the repository needs its own path:
  `eggscene scenes DIR` copies the examples with the schema beside them
  (`$schema=eggscene.schema.json`), and `eggscene docs --schema` prints where the installed
  copy is. The schema states each key's type, range and default and the rules between keys
  that JSON Schema can say (listed under **Between keys** below); the others, such as `far`
  > `near`, unique names, the budgets and the formulas, only `eggscene check` knows.

This page is generated from the code's field tables by `eggscene schema --markdown`.
"""

ERRORS = """\
Every problem in a file is reported in one run, each as
`FILE:LINE:COLUMN: KEY.PATH: what is wrong (hint)`, for example

    bad.yaml:1:17: camera.fov_y: 0 is out of range (must be >= 0.112 and < 180)
    bad.yaml:2:11: lights[0].colour: unknown key (did you mean 'color'?)

`--set KEY.PATH=VALUE` (on `check`, `render`, `run`, `shader`, `export`, `explain` and
`normals`) sets any key from the command line; list items are reached by name
(`lights.blue.orbit.azimuth=90`, and, names being unique across the scene,
`objects.egg.normals=none` for an object among another's `children`) or index
(`lights.0...`), and the value is read as YAML and checked like the file. A problem in a
value is placed at its option, counted in command-line order: `--set #2: lights[0].color: ...`.

Warnings are printed the same way with `warning:` before the message; the scene still loads
(`eggscene check --strict` refuses it): a colour of whole numbers that looks like 8-bit
levels, one above 2 or most above 1 ("looks like 0-255; colours are 0..1"; `[0, 0, 2]`, an
over-bright blue, is allowed as it is), an angle that equals a common radian value (1.5708,
3.1416, 0.7854, 6.2832: "angles are degrees"), a scene without lights or without objects.
"""


def tables() -> list[tuple[str, Table, str | None]]:
    """(key path, table, the key whose option it is or None) of every concept, in the order a
    reader meets them."""
    out: list[tuple[str, Table, str | None]] = []
    seen: set[str] = set()

    def visit(path: str, table: Table, variant: str | None) -> None:
        if table.name in seen:
            return
        seen.add(table.name)
        out.append((path, table, variant))
        for f in table.fields:
            for child, suffix in _children(f):
                if isinstance(f.kind, Variant):
                    visit(path, child, f.key)
                else:
                    visit((f"{path}.{f.key}" if path else f.key) + suffix, child, None)

    visit("", SCENE, None)
    return out


def _children(f: Field) -> Iterator[tuple[Table, str]]:
    kind = f.kind
    if isinstance(kind, Section | Reference):
        yield kind.table(), ""
    elif isinstance(kind, Items):
        yield kind.table(), "[]"
    elif isinstance(kind, NamedMap):
        yield kind.table(), ".NAME"
    elif isinstance(kind, Variant):
        for make in kind.tables.values():
            yield make(), ""


def markdown() -> str:
    """The text of docs/scene-format.md."""
    parts = ["# The eggscene scene format\n", INTRO, "## Example\n", f"```yaml\n{EXAMPLE}```\n"]
    parts.append("## Sections\n")
    parts += [f"- [{_title(*entry)}](#{_anchor(entry[1])})" for entry in tables()]
    parts.append("")
    for path, table, variant in tables():
        parts.append(_section(path, table, variant))
        if table.name == "lighting":
            parts.append("The colour of a point p, per channel, every vector unit and in eye "
                         "space (the eye at the origin, looking down -z):\n\n"
                         + textwrap.indent(FORMULA, "    "))  # fmt: skip
            parts.append(
                "ke is the material's emission, Ga the global ambient, Ia, Id and Is a light's "
                "ambient, diffuse and specular colours, D a spot's axis; the sum is clamped to "
                "[0, 1] (with `gouraud` shading at each vertex before interpolation, as OpenGL "
                "does).\n"
            )
    parts += ["## Errors and warnings\n", ERRORS]
    return "\n".join(parts)


def _title(path: str, table: Table, variant: str | None) -> str:
    if not path:
        return f"{table.name} (the top level)"
    if variant:
        return f"{table.name} (`{path}` with `{variant}: {table.name}`)"
    return f"{table.name} (`{path}`)"


def _anchor(table: Table) -> str:
    return table.name


def _section(path: str, table: Table, variant: str | None) -> str:
    lines = [f'<a id="{_anchor(table)}"></a>', f"## {_title(path, table, variant)}\n"]
    if table.doc:
        lines.append(textwrap.fill(table.doc, 96) + "\n")
    lines.append("| key | type | range | default | meaning |")
    lines.append("|---|---|---|---|---|")
    for f in table.fields:
        doc = f.doc + (" (required)" if f.required else "")
        row = [f"`{f.key}`", _type(f), _range(f), _default(table, f), doc]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |")
    lines.append("")
    rules = inspect.getdoc(table.check) if table.check else None
    if rules:
        said = [what for what, _ in table.schema_rules]
        knows = (f" The editor's schema says {'; '.join(said)}; the rest only `eggscene check` "
                 "knows." if said else " Only `eggscene check` knows these (JSON Schema "
                 "cannot say them).")  # fmt: skip
        lines.append(textwrap.fill("**Between keys:** " + rules + knows, 96) + "\n")
    example = _defaults_yaml(path, table, variant)
    if example:
        lines += ["Its defaults, spelled out:\n", "```yaml", example, "```\n"]
    return "\n".join(lines)


def _link(table: Table) -> str:
    return f"[{table.name}](#{_anchor(table)})"


def _type(f: Field) -> str:
    kind = f.kind
    if isinstance(kind, Number):
        return "integer" if kind.integer else "number"
    if isinstance(kind, Vector):
        if kind.colour:
            return "RGB [r, g, b]"
        names = kind.names or {3: "[x, y, z]"}.get(kind.count, f"{kind.count}")
        item = "integers" if kind.item.integer else "numbers"
        return f"{names} {item}"
    if isinstance(kind, Flag):
        return "true or false"
    if isinstance(kind, Text):
        return "string"
    if isinstance(kind, Choice | Variant):
        return " or ".join(f"`{o}`" for o in kind.options)
    if isinstance(kind, Section):
        return f"mapping: {_link(kind.table())}"
    if isinstance(kind, Items):
        return f"list of {_link(kind.table())}"
    if isinstance(kind, NamedMap):
        return f"mapping of names to {_link(kind.table())}"
    if isinstance(kind, Reference):
        return f"a name from `{kind.section}`, or a {_link(kind.table())}"
    if isinstance(kind, Scale):
        return "number or [x, y, z]"
    if isinstance(kind, Expression):
        return "formula in u, v" if kind.count == 1 else f"list of {kind.count} formulas"
    if isinstance(kind, Grid):
        return "integer or [nu, nv]"
    raise TypeError(f"{f.key}: no type for {kind!r}")


def _bounds(kind: Number) -> str:
    if kind.only:
        return "one of " + ", ".join(_num(x) for x in kind.only)
    parts = []
    if kind.low > -math.inf:
        parts.append(f"{'>' if kind.low_open else '>='} {_num(kind.low)}")
    if kind.high < math.inf:
        parts.append(f"{'<' if kind.high_open else '<='} {_num(kind.high)}")
    if kind.nonzero:
        parts.append("not 0")
    text = " and ".join(parts)
    if kind.also:
        text += ", or " + " or ".join(_num(x) for x in kind.also)
    return text


def _range(f: Field) -> str:
    kind = f.kind
    if isinstance(kind, Number):
        text = _bounds(kind) or "any"
        return f"{text}, {kind.unit}" if kind.unit else text
    if isinstance(kind, Vector):
        text = _bounds(kind.item)
        text = f"each {text}" if text else "any"
        return text + ("; not all 0" if kind.nonzero else "")
    if isinstance(kind, Items) and kind.max_items is not None:
        return f"at most {kind.max_items}"
    if isinstance(kind, Scale):
        return "none 0"
    if isinstance(kind, Expression):
        return f"at most {MAX_LENGTH:,} characters, {MAX_DEPTH} levels of nesting"
    if isinstance(kind, Grid):
        return f"each {kind.low}..{kind.high}"
    return ""


def _default(table: Table, f: Field) -> str:
    if isinstance(f.kind, Items | NamedMap):
        return "none"
    if f.required:
        return ""
    if f.key == "name" and table.auto_name is not None:
        return "automatic (e.g. `light0`, `egg1`)"
    if isinstance(f.kind, Section | Reference):
        return "none" if table.default(f) is None else f"{f.kind.table().name}'s defaults"
    value = table.file_default(f)
    if value is None:
        return "none"
    return f"`{_yaml(value)}`"


def _yaml(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple | list):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if isinstance(value, float):
        return _num(value)
    return str(value)


def _num(x: float) -> str:
    if isinstance(x, float) and math.isinf(x):
        return ".inf" if x > 0 else "-.inf"  # YAML's spelling
    return f"{x:g}" if isinstance(x, float) else str(x)


def _defaults_yaml(path: str, table: Table, variant: str | None) -> str:
    """The table's plain keys with their defaults as YAML, at their place in a file (sections
    and lists left out)."""
    plain = (Number, Vector, Flag, Choice)
    rows = [
        f"{f.key}: {_yaml(table.file_default(f))}"
        for f in table.fields
        if isinstance(f.kind, plain) and table.file_default(f) is not None
    ]
    if variant:
        rows.insert(0, f"{variant}: {table.name}")
    if not rows:
        return ""
    parts = path.replace("[]", ".[]").split(".") if path else []
    for part in reversed(parts):  # inside out: each key wraps what is under it
        if part == "[]":
            rows = [("- " if i == 0 else "  ") + row for i, row in enumerate(rows)]
        else:
            rows = [f"{part}:"] + ["  " + row for row in rows]
    return "\n".join(rows)
