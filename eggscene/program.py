"""The lit shader program a scene gets: its key, its defines and its GLSL source. No GL here.

The GLSL lives in `eggscene/glsl/*.glsl` chunks. A stage's entry chunk (`lit_vertex`,
`lit_geometry`, `lit_fragment`) starts with `#version`; `assemble` puts the key's `#define`s
right after it, then a `#line` so that the driver's line numbers are the chunk's own, and
replaces every `#include <name>` line by that chunk (once per stage), framed by `#line`
directives.

Where the lighting is evaluated depends on the shading mode, as in the classic trio: phong
per fragment (`lit_fragment`), gouraud per vertex (`lit_vertex`, interpolated as GL_SMOOTH),
flat once per triangle, at its centroid with its face normal (`lit_geometry`: only the flat
program has a geometry stage, see `ProgramKey.stages`).

`ProgramKey` is both what produces the defines and the program cache's key: two scenes
with equal keys get the same program, so what is left out of a program (a second light,
attenuation, specular, emission) is exactly what the key says.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from eggscene.scene import MAX_LIGHTS, Scene

SHADINGS = ("phong", "gouraud", "flat")
MODELS = ("phong", "blinn")
VIEWERS = ("local", "infinite")
STAGES = {"vertex": "lit_vertex", "geometry": "lit_geometry", "fragment": "lit_fragment"}

CHUNK_DIR = Path(__file__).parent / "glsl"
_INCLUDE = re.compile(r"^\s*#\s*include\s*<([^>]*)>\s*(//.*)?$")
_VERSION = re.compile(r"^\s*#\s*version\b")


class ShaderError(Exception):
    """A shader chunk is missing, an include is malformed, or the driver rejected the GLSL."""


@dataclass(frozen=True)
class ProgramKey:
    """Everything that changes the lit program's text; equal keys share one program.

    Fields that cannot matter are normalised away in `__post_init__` (the specular model and
    the viewer without specular, attenuated ambient without attenuation), so that scenes that
    would compile to the same text get equal keys.

    Attributes
    ----------
    num_point_lights : int, 0..8, the scene's enabled lights
    shading : 'phong' (per fragment), 'gouraud' (per vertex) or 'flat' (once per triangle)
    specular : 'phong' ((R.V)^n), 'blinn' ((N.H)^n) or None: no specular code at all
    viewer : 'local' or 'infinite' with specular, else None
    attenuation : bool, whether any light has attenuation other than (1, 0, 0)
    attenuate_ambient : bool, whether the light's ambient term is attenuated too
    emission : bool, whether any drawn material emits
    clamp_output : bool, clamp the colour to [0, 1] (False only for NaN diagnostics, where
        a clamp would hide a NaN on drivers whose min/max drop NaN, as llvmpipe's do)
    """

    num_point_lights: int = 1
    shading: str = "phong"
    specular: str | None = "phong"
    viewer: str | None = "local"
    attenuation: bool = False
    attenuate_ambient: bool = False
    emission: bool = False
    clamp_output: bool = True

    def __post_init__(self) -> None:
        if not 0 <= self.num_point_lights <= MAX_LIGHTS:
            raise ValueError(
                f"{self.num_point_lights} point lights; between 0 and {MAX_LIGHTS} allowed"
            )
        _check_choice("shading", self.shading, SHADINGS)
        if self.specular is None or self.num_point_lights == 0:
            object.__setattr__(self, "specular", None)
            object.__setattr__(self, "viewer", None)
        else:
            _check_choice("specular", self.specular, MODELS)
            _check_choice("viewer", self.viewer, VIEWERS)
        if self.num_point_lights == 0:
            object.__setattr__(self, "attenuation", False)
        if not self.attenuation:
            object.__setattr__(self, "attenuate_ambient", False)

    @classmethod
    def for_scene(cls, scene: Scene, clamp_output: bool = True) -> ProgramKey:
        """The key of the program that draws `scene`: only what its drawn objects need."""
        lights = scene.enabled_lights
        materials = [item.node.material for item in scene.draw_items()]
        specular = any(m.has_specular for m in materials) and any(
            any(c > 0 for c in light.specular) for light in lights
        )
        lighting = scene.lighting
        return cls(
            num_point_lights=len(lights),
            shading=lighting.shading,
            specular=lighting.model if specular else None,
            viewer=lighting.viewer,
            attenuation=any(not light.attenuation.is_none for light in lights),
            attenuate_ambient=lighting.attenuate_ambient,
            emission=any(m.has_emission for m in materials),
            clamp_output=clamp_output,
        )

    @property
    def stages(self) -> tuple[str, ...]:
        """The program's stages in pipeline order: a geometry stage only for flat shading,
        which lights each triangle once there."""
        if self.shading == "flat":
            return ("vertex", "geometry", "fragment")
        return ("vertex", "fragment")

    def defines(self) -> tuple[tuple[str, str], ...]:
        """(name, value) pairs, in order, each becoming `#define NAME VALUE`."""
        out = [("NUM_POINT_LIGHTS", str(self.num_point_lights)), (f"SHADING_{self.shading}", "")]
        if self.specular is not None:
            out += [("USE_SPECULAR", ""), (f"SPECULAR_{self.specular}", "")]
            out.append((f"VIEWER_{self.viewer}", ""))
        if self.attenuation:
            out.append(("USE_ATTENUATION", ""))
        if self.attenuate_ambient:
            out.append(("ATTENUATE_AMBIENT", ""))
        if self.emission:
            out.append(("USE_EMISSION", ""))
        if self.clamp_output:
            out.append(("CLAMP_OUTPUT", ""))
        return tuple((name.upper(), value) for name, value in out)


def _check_choice(name: str, value: object, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{name} {value!r}: expected one of {', '.join(choices)}")


@cache
def _chunk_file(name: str) -> str | None:
    path = CHUNK_DIR / f"{name}.glsl"
    return path.read_text(encoding="utf-8") if path.is_file() else None


def chunk_names() -> tuple[str, ...]:
    """The chunks shipped in `eggscene/glsl/`, sorted."""
    return tuple(sorted(p.stem for p in CHUNK_DIR.glob("*.glsl")))


@dataclass(frozen=True)
class ShaderSource:
    """One assembled stage.

    Attributes
    ----------
    stage : 'vertex', 'geometry' or 'fragment'
    text : str, the GLSL given to the driver
    chunks : tuple of chunk names; chunk i is GLSL source string number i + 1 in `#line`
        directives (0 is the `#version` and `#define` preamble)
    origins : tuple, per line of `text`, (chunk name, line in that chunk) or None for the
        lines `assemble` wrote itself
    chunk_texts : the text of every chunk used, by name
    """

    stage: str
    text: str
    chunks: tuple[str, ...]
    origins: tuple[tuple[str, int] | None, ...]
    chunk_texts: Mapping[str, str] = field(repr=False)

    @property
    def flat_text(self) -> str:
        """`text` with every `#line` directive blanked: the driver then reports the physical
        line numbers of `text`, which `origins` maps back to chunks. Some drivers (Mesa)
        ignore the source string number of `#line`, so a chunk cannot be told from its
        line number alone; compiling this text on failure removes the ambiguity."""
        return "\n".join("" if _is_line_directive(s) else s for s in self.text.split("\n"))

    def origin(self, source_string: int, line: int) -> tuple[str, int] | None:
        """The (chunk, line) a driver's `source_string:line` refers to.

        Source string 0 is read as a physical line of `text` (what the driver reports for
        `flat_text`, and for the preamble); source string i > 0 as line `line` of chunk i.
        """
        if source_string > 0:
            if source_string <= len(self.chunks):
                return self.chunks[source_string - 1], line
            return None
        if 1 <= line <= len(self.origins):
            return self.origins[line - 1]
        return None


def _is_line_directive(text: str) -> bool:
    return text.lstrip().startswith("#line")


def assemble(key: ProgramKey, stage: str, chunks: Mapping[str, str] | None = None) -> ShaderSource:
    """The GLSL of one stage of the program for `key`.

    Parameters
    ----------
    key : what to define
    stage : one of `key.stages`: 'vertex', 'fragment', and 'geometry' for flat shading
    chunks : chunk texts by name that replace or add to those in `eggscene/glsl/` (for
        tests and experiments); None uses the shipped chunks only

    Raises
    ------
    ValueError
        for a stage the key's program does not have
    ShaderError
        for an unknown chunk (naming the chunk that includes it, with its line), an include
        cycle, a missing `#version` in the entry chunk or a `#version` in an included one.
    """
    if stage not in key.stages:
        raise ValueError(
            f"stage {stage!r}: the {key.shading} shading program's stages are "
            f"{', '.join(key.stages)}"
        )
    overrides = dict(chunks or {})

    def chunk_text(name: str) -> str | None:
        return overrides[name] if name in overrides else _chunk_file(name)

    entry = STAGES[stage]
    entry_text = chunk_text(entry)
    if entry_text is None:
        raise ShaderError(f"no chunk {entry}.glsl for the {stage} stage in {CHUNK_DIR}")
    entry_lines = entry_text.split("\n")
    if not _VERSION.match(entry_lines[0]):
        raise ShaderError(f"{entry}.glsl:1: the entry chunk must start with #version")

    out: list[str] = [entry_lines[0].strip()]
    origins: list[tuple[str, int] | None] = [(entry, 1)]
    for name, value in key.defines():
        out.append(f"#define {name} {value}".rstrip())
        origins.append(None)

    names: list[str] = []
    texts: dict[str, str] = {}

    def emit(name: str, lines: list[str], first: int, stack: tuple[str, ...]) -> None:
        if name not in names:
            names.append(name)
            texts[name] = chunk_text(name) or ""
        number = names.index(name) + 1
        out.append(f"#line {first} {number}")  # the next line is line `first` of chunk `number`
        origins.append(None)
        for i, text in enumerate(lines[first - 1 :], start=first):
            match = _INCLUDE.match(text)
            if match is None:
                if _VERSION.match(text):
                    raise ShaderError(f"{name}.glsl:{i}: #version is only allowed in {entry}")
                out.append(text)
                origins.append((name, i))
                continue
            child = match.group(1).strip()
            if child in stack:
                cycle = " -> ".join((*stack, child))
                raise ShaderError(f"{name}.glsl:{i}: #include <{child}>: include cycle {cycle}")
            if child in names:  # included once per stage, like #pragma once
                out.append(f"// #include <{child}>: already included")
                origins.append((name, i))
                continue
            child_text = chunk_text(child)
            if child_text is None:
                known = ", ".join(sorted({*chunk_names(), *overrides}))
                raise ShaderError(
                    f"{name}.glsl:{i}: #include <{child}>: no chunk named {child!r} "
                    f"(known chunks: {known})"
                )
            emit(child, child_text.split("\n"), 1, (*stack, child))
            out.append(f"#line {i + 1} {names.index(name) + 1}")
            origins.append(None)

    emit(entry, entry_lines, 2, (entry,))
    return ShaderSource(stage, "\n".join(out), tuple(names), tuple(origins), texts)


def program_sources(
    key: ProgramKey, chunks: Mapping[str, str] | None = None
) -> tuple[ShaderSource, ...]:
    """The sources of the program for `key`, one per stage of `key.stages`, in that order:
    (vertex, fragment), or (vertex, geometry, fragment) for flat shading; see `assemble`."""
    return tuple(assemble(key, stage, chunks) for stage in key.stages)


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
        blocks.append(f"{name}.glsl:{line}: {entry}")
        lines = source.chunk_texts[name].split("\n")
        width = len(str(min(len(lines), line + context)))
        for i in range(max(1, line - context), min(len(lines), line + context) + 1):
            mark = ">" if i == line else " "
            blocks.append(f"  {mark} {i:>{width}} | {lines[i - 1]}")
    return "\n".join(blocks)
