"""What a fresh install and a clone get: the dependency bounds that work, the licence, and a
.gitignore for the outputs the README's own commands write."""

from __future__ import annotations

import importlib.metadata
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).parents[2]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _lower_bound(name: str) -> tuple[int, ...]:
    (spec,) = (d for d in PROJECT["dependencies"] if re.match(rf"{name}\b", d, re.IGNORECASE))
    match = re.search(r">=\s*([\d.]+)", spec)
    assert match, f"{spec!r} has no lower bound"
    return tuple(int(part) for part in match.group(1).split("."))


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in re.findall(r"\d+", text)[:3])


def test_pyglet_lower_bound_is_the_first_release_that_works():
    """pyglet 2.0 has no `pyglet.display` (the window needs it: 2.1 on), and up to 2.1.9 a
    mat3 uniform takes 6 numbers, not 9 (pyglet issue 1363, fixed in 2.1.10), so the normals
    overlay fails. 2.1.10 passes the GL and window tests; 2.1.9 fails that one."""
    assert _lower_bound("pyglet") >= (2, 1, 10)


def test_installed_pyglet_meets_the_bound():
    assert _version(importlib.metadata.version("pyglet")) >= _lower_bound("pyglet")
