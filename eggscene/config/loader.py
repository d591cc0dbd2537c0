"""`load_scene`: YAML text -> a frozen, validated `Scene`, with every problem reported at once.

Phase one of two (see STYLE.md): this module reads the file safely, builds the node tree with
`yamltree`, grafts the `--set` overrides on it and hands it to `walker.Walker`, which
checks every key against the concepts' field tables, fills in defaults, converts degrees to
radians, resolves materials and applies the preset. Problems are collected, not raised one by one;
one `SceneError` carries them all, in reading order. Nothing after it touches raw YAML.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

from eggscene.config import overrides as grafts
from eggscene.config import yamltree
from eggscene.config.walker import Walker
from eggscene.errors import Problem, SceneError
from eggscene.files import Unreadable, read_regular
from eggscene.scene import Scene


def load_scene(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """Load and validate the scene file at `path`, with `--set`-style `overrides` applied.

    Raises
    ------
    SceneError
        listing every problem, each with file, line, column and key path.
    """
    path = Path(path)
    name = shown(path)
    raw = read_scene_bytes(path, name)
    text = _decode(raw, name)
    return load_scene_text(text, name=name, overrides=overrides, source=path)


def shown(path: str | Path) -> str:
    """The file's name as messages print it: a name that is not UTF-8 (bytes the file
    system gave, kept as surrogates) shows its bad bytes as \\xNN, so that printing it never
    fails."""
    text = str(path)
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    return text


def read_scene_bytes(path: str | Path, name: str | None = None) -> bytes:
    """The bytes of the scene file at `path`: a regular file of at most MAX_FILE_BYTES, read
    by `files.read_regular` (without blocking, never past the limit).

    Raises
    ------
    SceneError
        saying what the file is, or why it could not be read.
    """
    name = shown(Path(path)) if name is None else name
    try:
        return read_regular(path, yamltree.MAX_FILE_BYTES, "scene",
                            "a scene is a few kilobytes; is this the right file?")
    except Unreadable as error:
        raise SceneError([Problem(name, None, None, "", error.message, error.hint)]) from None


def read_stream_bytes(stream: BinaryIO, name: str) -> bytes:
    """At most MAX_FILE_BYTES of `stream` (standard input, when `-` is asked for)."""
    raw = stream.read(yamltree.MAX_FILE_BYTES + 1)
    if len(raw) > yamltree.MAX_FILE_BYTES:
        raise SceneError([Problem(name, None, None, "",
                                  f"input is over the {yamltree.MAX_FILE_BYTES:,}-byte limit")])
    return raw


def load_scene_bytes(
    raw: bytes, name: str = "<stdin>", overrides: Sequence[str] = ()
) -> Scene:
    """Like `load_scene`, from the file's bytes (`-`: standard input, read by the caller)."""
    return load_scene_text(_decode(raw, name), name=name, overrides=overrides)


def _decode(raw: bytes, name: str) -> str:
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SceneError(
            [Problem(name, None, None, "", f"not UTF-8 text (byte {error.start})",
                     "save it as UTF-8")]  # fmt: skip
        ) from None


def load_scene_text(
    text: str,
    name: str = "<string>",
    overrides: Sequence[str] = (),
    source: Path | None = None,
) -> Scene:
    """Like `load_scene`, from the YAML `text`; `name` is the file name used in messages."""
    problems: list[Problem] = []
    try:
        root = yamltree.compose(text, name)
    except yamltree.TreeError as error:
        raise SceneError([_tree_problem(error)]) from None
    for number, override in enumerate(overrides, 1):
        try:
            parts, value = grafts.parse_override(override, number)
            if root is not None:  # an empty file stays empty: a truncated file is no scene
                root = grafts.apply_override(root, parts, value, grafts.label(number))
        except yamltree.TreeError as error:
            problems.append(_tree_problem(error))
    default_title = Path(name).stem if source is not None else "eggscene"
    walker = Walker(name, source)
    scene = walker.scene(root, default_title, source)
    problems += walker.problems
    labels = [grafts.label(number) for number in range(1, len(overrides) + 1)]
    if problems:
        raise SceneError(sorted(problems, key=lambda p: _reading_order(p, labels)))
    warnings = sorted(scene.warnings, key=lambda p: _reading_order(p, labels))
    return dataclasses.replace(scene, warnings=tuple(warnings))


def _tree_problem(error: yamltree.TreeError) -> Problem:
    p = error.place
    return Problem(p.file, p.line, p.column, "", error.message, error.hint)


def _reading_order(p: Problem, labels: list[str]) -> tuple:
    # The file's problems by line, then those of each --set in command-line order.
    where = labels.index(p.file) + 1 if p.file in labels else 0
    return (where, p.line or 0, p.column or 0)
