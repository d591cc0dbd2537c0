"""Assembling a program's GLSL from the chunks in `glsl/`. No GL here.

The GLSL lives in `eggscene/shading/glsl/*.glsl` chunks. A stage's entry chunk (`lit_vertex`,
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

from eggscene.shading import lights, materials
from eggscene.shading.program import FUNCTION_CHUNK, ProgramKey, ShaderError

STAGES = {"vertex": "lit_vertex", "geometry": "lit_geometry", "fragment": "lit_fragment"}

CHUNK_DIR = Path(__file__).parent / "glsl"
_INCLUDE = re.compile(r"^\s*#\s*include\s*<([^>]*)>\s*(//.*)?$")
_VERSION = re.compile(r"^\s*#\s*version\b")

GENERATED = {lights.CHUNK: lights.declaration, materials.CHUNK: materials.declaration}
"""Chunks written by Python from a table, by name: included like the files, so that their
declarations cannot drift from the code that fills them."""


@cache
def _chunk_file(name: str) -> str | None:
    if name in GENERATED:
        return GENERATED[name]()
    path = CHUNK_DIR / f"{name}.glsl"
    return path.read_text(encoding="utf-8") if path.is_file() else None


def chunk_names() -> tuple[str, ...]:
    """The chunks shipped in `eggscene/shading/glsl/` and the generated ones, sorted."""
    return tuple(sorted({*(p.stem for p in CHUNK_DIR.glob("*.glsl")), *GENERATED}))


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
    labels : how messages name a chunk that is not one of ours, by chunk name (the student's
        `light_function` is `my_light.glsl`); the others are `NAME.glsl`
    """

    stage: str
    text: str
    chunks: tuple[str, ...]
    origins: tuple[tuple[str, int] | None, ...]
    chunk_texts: Mapping[str, str] = field(repr=False)
    labels: Mapping[str, str] = field(default_factory=dict, repr=False)

    def label(self, chunk: str) -> str:
        """The file name messages give `chunk`: the student's own, or `chunk.glsl`."""
        return self.labels.get(chunk, f"{chunk}.glsl")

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


def assemble(
    key: ProgramKey, stage: str, chunks: Mapping[str, str] | None = None,
    entry: str | None = None,
) -> ShaderSource:
    """The GLSL of one stage of the program for `key`.

    Parameters
    ----------
    key : what to define
    stage : one of `key.stages`: 'vertex', 'fragment', and 'geometry' for flat shading
    chunks : chunk texts by name that replace or add to those in `eggscene/shading/glsl/`
        (for tests and experiments); None uses the shipped chunks only
    entry : the stage's entry chunk in place of the lit program's (`STAGES`): another
        program built from the same chunks and defines (the grader's probe)

    Raises
    ------
    ValueError
        for a stage the key's program does not have
    ShaderError
        for an unknown chunk (naming the chunk that includes it, with its line), an include
        cycle, a missing `#version` in the entry chunk or a `#version` in an included one.
    """
    if entry is None and stage not in key.stages:
        raise ValueError(
            f"stage {stage!r}: the {key.shading} shading program's stages are "
            f"{', '.join(key.stages)}"
        )
    overrides = dict(chunks or {})
    labels: dict[str, str] = {}
    if key.function is not None:
        labels[FUNCTION_CHUNK], overrides[FUNCTION_CHUNK] = key.function
    # the student's term replaces the built-in one in every stage that lights
    aliases = {"lighting": "lighting_function"} if key.function is not None else {}

    def chunk_text(name: str) -> str | None:
        return overrides[name] if name in overrides else _chunk_file(name)

    def label(name: str) -> str:
        return labels.get(name, f"{name}.glsl")

    entry = STAGES[stage] if entry is None else entry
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
                    raise ShaderError(f"{label(name)}:{i}: #version is only allowed in {entry}")
                out.append(text)
                origins.append((name, i))
                continue
            child = match.group(1).strip()
            if name == FUNCTION_CHUNK and key.function is not None:
                raise ShaderError(f"{label(name)}:{i}: #include is not allowed in light_term's "
                                  "file: it is one self-contained piece of GLSL")
            child = aliases.get(child, child)
            if child in stack:
                cycle = " -> ".join((*stack, child))
                raise ShaderError(f"{label(name)}:{i}: #include <{child}>: include cycle {cycle}")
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
    return ShaderSource(stage, "\n".join(out), tuple(names), tuple(origins), texts, labels)


def program_sources(
    key: ProgramKey, chunks: Mapping[str, str] | None = None
) -> tuple[ShaderSource, ...]:
    """The sources of the program for `key`, one per stage of `key.stages`, in that order:
    (vertex, fragment), or (vertex, geometry, fragment) for flat shading; see `assemble`."""
    return tuple(assemble(key, stage, chunks) for stage in key.stages)
