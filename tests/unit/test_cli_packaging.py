"""What a fresh install and a clone get: the dependency bounds that work, the licence, and a
.gitignore for the outputs the README's own commands write."""

from __future__ import annotations

import importlib.metadata
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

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


def test_the_licence_is_the_mit_licence_pyproject_names():
    assert PROJECT["license"] == "MIT"
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License\n")
    assert "Copyright (c) 2026 the eggscene authors" in text
    assert "Permission is hereby granted, free of charge" in text


def _git(*args: str) -> subprocess.CompletedProcess[str]:
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)


# What the README's commands leave in a clone: `render -o teapot.png` in the working directory,
# the benchmark's out.png, the window's screenshots beside the scene, `make bench`'s venv.
OUTPUTS = [
    "teapot.png",
    "teapot.jpg",
    "both.png",
    "out.png",
    "scenes/two_lights-20260714-093012.png",
    "scenes/two_lights-20260714-093012-2.png",
    ".venv-bench/bin/python",
    ".venv/bin/eggscene",
]
COMMITTED = [
    "docs/gallery/teapot.png",
    "docs/gallery/two_lights_moved.png",
    "docs/app_hud.png",
    "docs/numerics/stiff.png",
    "scenes/two_lights.yaml",
]


@pytest.mark.parametrize("path", OUTPUTS)
def test_gitignore_covers_the_readmes_outputs(path):
    assert _git("check-ignore", "-q", "--no-index", path).returncode == 0, path


@pytest.mark.parametrize("path", COMMITTED)
def test_gitignore_keeps_the_committed_pictures(path):
    assert _git("check-ignore", "-q", "--no-index", path).returncode == 1, path


def test_no_committed_file_is_ignored():
    result = _git("ls-files", "--cached", "--ignored", "--exclude-standard")
    assert result.returncode == 0 and result.stdout == ""


# The module each run-time dependency is imported as, where it differs from its name.
IMPORTED_AS = {"pyyaml": "yaml", "pillow": "PIL"}


def test_every_run_time_dependency_is_imported_by_eggscene():
    """A dependency nothing imports is an install's cost for nothing (ruamel.yaml stayed after
    save-back moved to editing the text in place, which keeps flow style and CRLF as a YAML
    round trip would not)."""
    sources = "\n".join(p.read_text() for p in (ROOT / "eggscene").rglob("*.py"))
    for spec in PROJECT["dependencies"]:
        name = re.match(r"[A-Za-z0-9_.-]+", spec).group(0).lower()
        module = IMPORTED_AS.get(name, name.replace("-", "_"))
        assert re.search(rf"^\s*(import|from) {re.escape(module)}\b", sources, re.MULTILINE), (
            f"{spec!r} is a run-time dependency that no module of eggscene imports"
        )
