"""`eggscene --version`: the package's version, written in one place (eggscene.__version__)."""

from __future__ import annotations

import importlib.metadata
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import eggscene
from eggscene.cli import main

ROOT = Path(__file__).parents[2]


def test_version_prints_the_package_version_and_exits_0(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out == f"eggscene {eggscene.__version__}\n"
    assert re.fullmatch(r"\d+\.\d+\.\d+", eggscene.__version__)


def test_version_from_the_command_line():
    result = subprocess.run(
        [sys.executable, "-m", "eggscene", "--version"], capture_output=True, text=True, cwd=ROOT
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == f"eggscene {eggscene.__version__}\n" and result.stderr == ""


def test_pyproject_takes_its_version_from_the_package():
    """One source: pyproject.toml has no version of its own to drift from __version__."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"]
    assert "version" in project["project"]["dynamic"]
    dynamic = project["tool"]["setuptools"]["dynamic"]["version"]
    assert dynamic == {"attr": "eggscene.__version__"}


def test_installed_metadata_agrees():
    try:
        installed = importlib.metadata.version("eggscene")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("eggscene is not installed (only on the path)")
    assert installed == eggscene.__version__
