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
    name = str(path)
    try:
        with path.open("rb") as f:  # no more than the limit: the path may be /dev/zero
            raw = f.read(yamltree.MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise SceneError([Problem(name, None, None, "", "no such file")]) from None
    except OSError as error:
        raise SceneError(
            [Problem(name, None, None, "", f"cannot read: {error.strerror}")]
        ) from None
    if len(raw) > yamltree.MAX_FILE_BYTES:
        raise SceneError(
            [
                Problem(
                    name,
                    None,
                    None,
                    "",
                    f"file is over the {yamltree.MAX_FILE_BYTES:,}-byte limit",
                    "a scene is a few kilobytes; is this the right file?",
                )
            ]
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SceneError(
            [
                Problem(
                    name, None, None, "", f"not UTF-8 text (byte {error.start})", "save it as UTF-8"
                )
            ]
        ) from None
    return load_scene_text(text, name=name, overrides=overrides, source=path)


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
            root = grafts.apply_override(root, parts, value, f"--set {override}")
        except yamltree.TreeError as error:
            problems.append(_tree_problem(error))
    default_title = Path(name).stem if source is not None else "eggscene"
    walker = Walker(name)
    scene = walker.scene(root, default_title, source)
    problems += walker.problems
    labels = [f"--set {o}" for o in overrides]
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
