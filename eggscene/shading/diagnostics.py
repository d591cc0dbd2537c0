"""What the compiler sees and what it says: `preprocess` (the text an `#if` leaves) and
`format_compile_error` (a driver's log mapped back to chunks and lines). No GL here."""

from __future__ import annotations

import re
from collections.abc import Mapping

from eggscene.shading.assemble import ShaderSource
from eggscene.shading.program import ShaderError

_DIRECTIVE = re.compile(r"^\s*#\s*(\w+)\s*(.*?)\s*(//.*)?$")
_EXPR_TOKEN = re.compile(r"\s*(defined|\d+|[A-Za-z_]\w*|&&|\|\||==|!=|<=|>=|[()!<>+\-])")
_PY_OPERATORS = {"&&": " and ", "||": " or ", "!": " not "}


def _evaluate(expression: str, defines: Mapping[str, str]) -> bool:
    """An `#if` expression of defined(NAME), integers, names, ! && || and comparisons."""
    tokens, pos = [], 0
    while pos < len(expression):
        match = _EXPR_TOKEN.match(expression, pos)
        if match is None:
            raise ShaderError(f"#if {expression}: cannot evaluate {expression[pos:]!r}")
        tokens.append(match.group(1))
        pos = match.end()
    out: list[str] = []
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token == "defined":
            name_at = i + 2 if tokens[i + 1 : i + 2] == ["("] else i + 1
            out.append("1" if tokens[name_at] in defines else "0")
            i = name_at + (2 if name_at == i + 2 else 1)
            continue
        if token[0].isalpha() or token[0] == "_":
            value = defines.get(token, "0")
            out.append(value if value.lstrip("-").isdigit() else "0")
        else:
            out.append(_PY_OPERATORS.get(token, token))
        i += 1
    return bool(eval(" ".join(out), {"__builtins__": {}}, {}))  # only the tokens above


def preprocess(text: str) -> str:
    """`text` with the lines its `#if` / `#ifdef` / `#else` directives disable left out, for
    reading what the compiler sees (`eggscene shader --preprocessed`, tests).

    Handles #define, #undef, #if, #ifdef, #ifndef, #elif, #else and #endif (no macro
    expansion); drops the conditional directives and `#line`, and runs of blank lines.
    """
    defines: dict[str, str] = {}
    # Per open #if: (the enclosing region is active, a branch was taken, this branch active)
    stack: list[tuple[bool, bool, bool]] = []
    out: list[str] = []

    def active() -> bool:
        return not stack or stack[-1][2]

    for line in text.split("\n"):
        match = _DIRECTIVE.match(line)
        directive, rest = (match.group(1), match.group(2)) if match else ("", "")
        if directive in ("if", "ifdef", "ifndef"):
            if directive == "if":
                taken = active() and _evaluate(rest, defines)
            else:
                taken = active() and ((rest.split()[0] in defines) == (directive == "ifdef"))
            stack.append((active(), taken, taken))
        elif directive in ("elif", "else"):
            outer, taken, _ = stack.pop()
            now = outer and not taken and (directive == "else" or _evaluate(rest, defines))
            stack.append((outer, taken or now, now))
        elif directive == "endif":
            stack.pop()
        elif not active() or directive == "line":
            continue
        else:
            if directive == "define":
                name, _, value = rest.partition(" ")
                defines[name] = value.strip()
            elif directive == "undef":
                defines.pop(rest, None)
            if line.strip() or (out and out[-1].strip()):
                out.append(line)
    return "\n".join(out).strip("\n") + "\n"


# Where drivers put the source string and line: Mesa `0:12(5): error`, NVIDIA
# `0(12) : error`, AMD / Intel / Apple `ERROR: 0:12: ...`.
_LOG_LOCATIONS = (
    re.compile(r"(?P<src>\d+):(?P<line>\d+)\(\d+\)"),
    re.compile(r"(?P<src>\d+)\((?P<line>\d+)\)"),
    re.compile(r"(?P<src>\d+):(?P<line>\d+)"),
)


def _log_location(entry: str) -> tuple[int, int] | None:
    for pattern in _LOG_LOCATIONS:
        match = pattern.search(entry)
        if match is not None:
            return int(match.group("src")), int(match.group("line"))
    return None


def format_compile_error(source: ShaderSource, log: str, context: int = 3) -> str:
    """A driver's compile log made readable: each message with its chunk and line, and the
    chunk's numbered lines around the fault (the faulty line marked `>`).

    Parameters
    ----------
    source : the stage that failed
    log : the driver's info log for `source.flat_text` (physical line numbers), or for
        `source.text` from a driver that honours `#line` source string numbers
    context : how many lines to show before and after the fault
    """
    blocks = [f"GLSL compile error in the {source.stage} stage:"]
    for entry in (line.strip() for line in log.splitlines()):
        if not entry:
            continue
        location = _log_location(entry)
        origin = source.origin(*location) if location is not None else None
        if origin is None:
            blocks.append(entry)
            continue
        name, line = origin
        blocks.append(f"{source.label(name)}:{line}: {entry}")
        lines = source.chunk_texts[name].split("\n")
        width = len(str(min(len(lines), line + context)))
        for i in range(max(1, line - context), min(len(lines), line + context) + 1):
            mark = ">" if i == line else " "
            blocks.append(f"  {mark} {i:>{width}} | {lines[i - 1]}")
    return "\n".join(blocks)


_CONTEXT_LINE = re.compile(r"^  [> ] +\d+ \| ")
# Mesa's `0:294(23): ` after the chunk's line: a place in the assembled stage, not in the file
_DRIVER_PLACE = re.compile(r"^(\S+:\d+: )\d+:\d+\(\d+\): ")


def brief_compile_error(text: str, errors: int = 2) -> str:
    """`format_compile_error`'s text (or a text holding it) cut to what a window's box can
    show: the lines before the log, its first `errors` messages each with its marked line
    only, then how many more there are. The driver repeats one mistake in many messages
    (`dot(vec3, error)`, each candidate...), which would fill the window."""
    out, shown, more = [], 0, 0
    in_log = keep_mark = False
    for line in text.split("\n"):
        if not in_log:
            out.append(line)
            in_log = "GLSL compile error in the " in line
        elif _CONTEXT_LINE.match(line):
            if keep_mark and line.startswith("  >"):
                out.append(line)
        elif shown < errors:
            shown += 1
            keep_mark = True
            out.append(_DRIVER_PLACE.sub(r"\1", line))
        else:
            more += 1
            keep_mark = False
    if more:
        out.append(f"({more} more from the compiler: see the terminal)")
    return "\n".join(out)
