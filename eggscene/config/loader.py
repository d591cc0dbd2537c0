"""`load_scene`: YAML text -> a frozen, validated `Scene`, with every problem reported at once.

Phase one of two (see STYLE.md): this module reads the file safely, builds the node tree with
`yamltree`, grafts the `--set` overrides on it and hands it to `walker.Walker`, which
checks every key against the concepts' field tables, fills in defaults, converts degrees to
radians, resolves materials and applies the preset. Problems are collected, not raised one by one;
one `SceneError` carries them all, in reading order. Nothing after it touches raw YAML.
"""

from __future__ import annotations

import dataclasses
import os
import stat
from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

from eggscene.config import overrides as grafts
from eggscene.config import yamltree
from eggscene.config.walker import Walker
from eggscene.errors import Problem, SceneError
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


def _kind(mode: int) -> str | None:
    """What a file that is not a regular one is, in a word or two; None for a regular file."""
    for test, what in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):  # fmt: skip
        if test(mode):
            return what
    return None if stat.S_ISREG(mode) else "not a regular file"


def read_scene_bytes(path: str | Path, name: str | None = None) -> bytes:
    """The bytes of the scene file at `path`: a regular file of at most MAX_FILE_BYTES.

    Opened without blocking, so that a FIFO (or a device such as /dev/zero, a directory) is
    refused at once instead of waiting for a writer, and never read past the limit, so that a
    huge or endless file costs no more than the limit.

    Raises
    ------
    SceneError
        saying what the file is, or why it could not be read.
    """
    name = shown(Path(path)) if name is None else name

    def refuse(message: str, hint: str | None = None) -> SceneError:
        return SceneError([Problem(name, None, None, "", message, hint)])

    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise refuse("no such file") from None
    except OSError as error:
        raise refuse(f"cannot read: {error.strerror}") from None
    try:
        what = _kind(os.fstat(fd).st_mode)
        if what is not None:
            raise refuse(f"is {what}, not a scene file",
                         "a scene is a regular file, not over the "
                         f"{yamltree.MAX_FILE_BYTES:,}-byte limit")
        chunks, left = [], yamltree.MAX_FILE_BYTES + 1
        while left > 0:  # a regular file: read() returns what there is, then b""
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as error:
        raise refuse(f"cannot read: {error.strerror}") from None
    finally:
        os.close(fd)
    raw = b"".join(chunks)
    if len(raw) > yamltree.MAX_FILE_BYTES:
        raise refuse(f"file is over the {yamltree.MAX_FILE_BYTES:,}-byte limit",
                     "a scene is a few kilobytes; is this the right file?")  # fmt: skip
    return raw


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
    for override in overrides:
        try:
            parts, value = grafts.parse_override(override)
            if root is not None:  # an empty file stays empty: a truncated file is no scene
                root = grafts.apply_override(root, parts, value, grafts.label(override))
        except yamltree.TreeError as error:
            problems.append(_tree_problem(error))
    default_title = Path(name).stem if source is not None else "eggscene"
    walker = Walker(name)
    scene = walker.scene(root, default_title, source)
    problems += walker.problems
    labels = [grafts.label(o) for o in overrides]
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
