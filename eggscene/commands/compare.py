"""`--compare KEY.PATH=VALUE` on `render`, `explain` and `run`: two sides of one scene, the
left as the file (and its `--set`s) says, the right with the comparison's overrides on top
(the `--set` syntax), drawn or explained side by side under the same camera and lights."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import numpy as np

from eggscene.commands.common import load_or_report
from eggscene.scene import Scene


def add_compare_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--compare", action="append", default=[], metavar="KEY.PATH=VALUE",
        help="also the scene with this override (the --set syntax; repeatable), on the right "
        "of the scene as it is, e.g. --compare output.encoding=srgb",
    )  # fmt: skip


def load_sides(
    path: str, overrides: Sequence[str], compare: Sequence[str]
) -> tuple[Scene, Scene] | None:
    """(left, right): the scene with `overrides`, and with `compare` after them; None after
    printing the problems of either to stderr (the right's name the --compare)."""
    left = load_or_report(path, list(overrides))
    if left is None:
        return None
    right = load_or_report(path, [*overrides, *compare])
    return None if right is None else (left, right)


def side_by_side(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Two (H, W, 3) pictures as one (H, 2W, 3), the left one first, each pixel its own."""
    return np.concatenate([left, right], axis=1)


def differing(left: object, right: object, path: str = "") -> list[str]:
    """The key paths (`lights[0].n_dot_l`) at which two JSON-like values differ, in order."""
    if isinstance(left, dict) and isinstance(right, dict):
        out = []
        for key in [*left, *(k for k in right if k not in left)]:
            out += differing(left.get(key), right.get(key), f"{path}.{key}" if path else key)
        return out
    if isinstance(left, list) and isinstance(right, list) and len(left) == len(right):
        if all(not isinstance(v, dict | list) for v in (*left, *right)):
            return [] if left == right else [path]  # a vector or a colour: one difference
        return [p for i, (a, b) in enumerate(zip(left, right, strict=True))
                for p in differing(a, b, f"{path}[{i}]")]  # fmt: skip
    return [] if left == right else [path]
