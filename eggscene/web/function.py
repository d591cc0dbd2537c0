"""The student's `light_term` (`lighting.function`, GLSL 3.30) in the page's GLSL ES 3.00.

The page compiles the student's text where the desktop does, in every lit stage, after the
ES preamble (`glsl_es.to_es`: `#version 300 es` and `precision highp`, so its floats are
float32 as on the desktop). One difference between the languages changes what a correct
file may say: GLSL 3.30 converts an int to a float implicitly (`max(nl, 0)`, `1 / d`,
`pow(s, 2)`), GLSL ES 3.00 never does and refuses the program. Everything else a
`light_term` uses (its types, the built-in functions, the `Light` and `Material` structs)
is the same in both.

`page_key` decides the text at export: the file as written when its page stages compile as
ES; else with its integer literals written as floats where 3.30 would have converted them
(`float_literals`); else the ES compiler's error, located in the student's file (the
file as written, its own line numbers), and no page. The stages are compiled by the
caller's `check` (the exporter's: Mesa compiles GLSL ES 3.00 in the headless context).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable

from eggscene.web import glsl_es
from eggscene.web.adapter import ProgramKey, ShaderError, ShaderSource, function_stages

_TOKEN = re.compile(
    r"(?P<skip>//[^\n]*|/\*.*?\*/|#[^\n]*)"  # comments and preprocessor lines: kept as written
    r"|(?P<float>(?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?[fF]?|\d+[eE][-+]?\d+[fF]?)"
    r"|(?P<other_number>0[xX][0-9a-fA-F]+[uU]?|\d+[uU])"
    r"|(?P<int>\d+)"
    r"|(?P<name>[A-Za-z_]\w*)"
    r"|(?P<op><<|>>|\S)",
    re.DOTALL,
)
INT_TYPES = frozenset({"int", "uint", "ivec2", "ivec3", "ivec4", "uvec2", "uvec3", "uvec4"})
"""Types whose declarations and constructors take ints as they are (not bool: in a
light_term its comparisons are of floats, `bool lit = nl > 0;`)."""
QUALIFIERS = frozenset({"const", "highp", "mediump", "lowp", "in", "out", "inout"})
INT_OPERATORS = frozenset({"%", "<<", ">>", "&", "|", "^", "~"})
"""Operators of ints only: a literal beside one stays an int."""


INT_GROUP_TOKENS = frozenset({"+", "-", "*", "/", "%", "(", ")"}) | INT_OPERATORS
"""What an integer-only group in parentheses may hold besides int literals."""


def float_literals(text: str) -> str:
    """`text` with each decimal integer literal that GLSL 3.30 would convert to a float
    written as one (`0` -> `0.0`): every one but those of an int declaration, an array
    index, a `for` or `switch` header, an int type's constructor, `case`, an int-only
    operator's operand, or an int / int division (which 3.30 divides as ints). Line
    breaks, comments and preprocessor lines are kept, so its lines are the file's.

    Where floats would change a value, the text is returned as written (the page then
    refuses it with the ES compiler's located error, never draws another number): an
    integer division in or beside parentheses of ints only (`(1 + 2) / 2` is 1 in 3.30),
    and an octal literal (`010` is 8)."""
    tokens = [(m.lastgroup, m.group(), m.start(), m.end()) for m in _TOKEN.finditer(text)]
    code = [t for t in tokens if t[0] != "skip"]
    if _changes_a_value(code):
        return text
    converted: list[int] = []  # where each literal to write as a float ends
    openers: list[bool] = []  # per open ( or [: whether ints inside it stay ints
    int_statement = False
    statement_start = True
    for i, (kind, value, _start, end) in enumerate(code):
        before = code[i - 1][1] if i > 0 else ""
        after = code[i + 1][1] if i + 1 < len(code) else ""
        if statement_start and kind == "name" and value not in QUALIFIERS:
            int_statement = value in INT_TYPES
            statement_start = False
        if value in ("(", "["):
            openers.append(value == "[" or before in INT_TYPES or before in ("for", "switch"))
        elif value in (")", "]") and openers:
            openers.pop()
        elif value in (";", "{", "}"):
            int_statement, statement_start = False, True
        elif value == ":" and not openers:
            statement_start = True
        if kind != "int":
            continue
        int_division = (before == "/" and i > 1 and code[i - 2][0] == "int") or (
            after == "/" and i + 2 < len(code) and code[i + 2][0] == "int")
        keep = (int_statement or any(openers) or before in INT_OPERATORS
                or after in INT_OPERATORS or before == "case" or int_division)  # fmt: skip
        if not keep:
            converted.append(end)
    out, last = [], 0
    for end in converted:
        out += [text[last:end], ".0"]
        last = end
    return "".join(out) + text[last:]


def _changes_a_value(code: list[tuple[str | None, str, int, int]]) -> bool:
    """Whether writing the literals of `code` (its tokens) as floats could change what it
    computes, beyond what the token rules of `float_literals` see: an octal literal, or a
    `/` or `%` inside or beside a parenthesised group of int literals only (not a call's)."""
    if any(kind == "int" and len(value) > 1 and value.startswith("0")
           for kind, value, _, _ in code):  # fmt: skip
        return True
    groups: list[tuple[int, bool]] = []  # open ( : (its index, ints only so far)
    for i, (kind, value, _, _) in enumerate(code):
        if value == "(":
            call = i > 0 and code[i - 1][0] == "name"
            groups.append((i, not call))
        elif value == ")" and groups:
            start, ints_only = groups.pop()
            inside = {v for _, v, _, _ in code[start + 1 : i]}
            if ints_only and (inside & {"/", "%"} or _int_division_beside(code, start, i)):
                return True
            if not ints_only and groups:  # a name or a float inside: so is the group around
                groups[-1] = (groups[-1][0], False)
        elif groups and not (kind == "int" or value in INT_GROUP_TOKENS):
            groups[-1] = (groups[-1][0], False)
    return False


def _int_division_beside(code: list[tuple[str | None, str, int, int]], start: int,
                         end: int) -> bool:  # fmt: skip
    """Whether the int group code[start..end] is divided by, or divides, an int literal or
    another parenthesised expression (`(1 + 2) / 2`, `6 / (1 + 2)`): 3.30 divides as ints."""
    def value(i: int) -> tuple[str | None, str]:
        return (code[i][0], code[i][1]) if 0 <= i < len(code) else (None, "")

    after, other_after = value(end + 1), value(end + 2)
    before, other_before = value(start - 1), value(start - 2)
    return (after[1] in ("/", "%") and (other_after[0] == "int" or other_after[1] == "(")) or (
        before[1] in ("/", "%") and (other_before[0] == "int" or other_before[1] == ")"))


def es_source(source: ShaderSource) -> ShaderSource:
    """An assembled desktop stage as the page compiles it (`glsl_es.to_es`), its lines'
    origins moved past the preamble's two precision lines, so that an error is located."""
    text = glsl_es.to_es(source.text)
    added = text.count("\n") - source.text.count("\n")
    origins = (source.origins[0], *(None,) * added, *source.origins[1:])
    return dataclasses.replace(source, text=text, origins=origins)


def page_key(key: ProgramKey, check: Callable[[ShaderSource], None],
             flat_vertex_chunk: str) -> ProgramKey:  # fmt: skip
    """`key` with the student's text as the page compiles it (see the module); `check`
    compiles a stage and raises `ShaderError` (located) when it does not compile.

    Raises
    ------
    ShaderError
        the ES compiler's error for the file as written, when neither text compiles.
    """
    if key.function is None:
        return key
    name, written = key.function
    floats = dataclasses.replace(key, function=(name, float_literals(written)))
    first_error = None
    for candidate in (key, floats) if floats.function != key.function else (key,):
        try:
            for source in function_stages(candidate, flat_vertex_chunk):
                check(es_source(source))
        except ShaderError as error:
            first_error = first_error or error
            continue
        return candidate
    # the first line says where, as every located error does; the driver's block follows
    text = str(first_error)
    where = next((line for line in text.splitlines() if line.startswith(f"{name}:")), name)
    raise ShaderError(f"{where} (the page's GLSL ES 3.00 refuses it; GLSL 3.30, which the "
                      f"desktop compiles, takes more)\n{text}")
