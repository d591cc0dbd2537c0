"""A non-editable install, from outside the repository: the wheel pip builds, installed into a
new venv (its dependencies taken from this one's site-packages, so that nothing is fetched),
has `eggscene normals`, checks a shipped example and shows the installed format reference."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(*command: str | Path, cwd: Path, timeout: float = 120) -> str:
    done = subprocess.run([str(c) for c in command], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, "PYTHONPATH": ""})  # fmt: skip
    assert done.returncode == 0, f"{command}: {done.returncode}\n{done.stdout}\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The bin/ folder of a venv with the wheel of this checkout installed."""
    where = tmp_path_factory.mktemp("install")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(where / "wheel"),
         str(ROOT)], cwd=where, capture_output=True, text=True, timeout=180)  # fmt: skip
    if build.returncode != 0:
        pytest.skip(f"pip cannot build a wheel here (its build backend is fetched): "
                    f"{build.stderr.strip().splitlines()[-1:]}")  # fmt: skip
    _run(sys.executable, "-m", "venv", "--without-pip", where / "venv", cwd=where)
    python = where / "venv" / "bin" / "python"
    purelib = _run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                   cwd=where).strip()  # fmt: skip
    # the dependencies, from this venv: a path line, so that its .pth files (this
    # checkout's editable install) are not run
    Path(purelib, "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    (wheel,) = (where / "wheel").glob("eggscene-*.whl")
    _run(sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps",
         "--no-index", wheel, cwd=where)  # fmt: skip
    return python.parent


def test_the_installed_package_is_the_wheel_not_the_checkout(installed, tmp_path):
    where = _run(installed / "python", "-c", "import eggscene; print(eggscene.__file__)",
                 cwd=tmp_path)  # fmt: skip
    assert "site-packages" in where and str(ROOT) not in where


def test_it_ships_the_examples_and_the_format_reference(installed, tmp_path):
    scenes = _run(installed / "eggscene", "scenes", cwd=tmp_path).split()
    names = sorted(Path(s).name for s in scenes)
    assert names == sorted(p.name for p in (ROOT / "scenes").glob("*.yaml"))
    assert all("site-packages" in s for s in scenes)
    reference = Path(_run(installed / "eggscene", "docs", cwd=tmp_path).strip())
    assert reference.read_text() == (ROOT / "docs" / "scene-format.md").read_text()
    schema = Path(_run(installed / "eggscene", "docs", "--schema", cwd=tmp_path).strip())
    assert schema.read_text() == (ROOT / "docs" / "eggscene.schema.json").read_text()
    assert "eggscene docs" in _run(installed / "eggscene", "--help", cwd=tmp_path)


def test_check_and_normals_run_on_a_shipped_example(installed, tmp_path):
    teapot = next(s for s in _run(installed / "eggscene", "scenes", cwd=tmp_path).split()
                  if s.endswith("teapot.yaml"))  # fmt: skip
    assert _run(installed / "eggscene", "check", teapot, cwd=tmp_path).endswith(": ok\n")
    out = _run(installed / "eggscene", "normals", teapot, "--random", "10", cwd=tmp_path)
    assert out.rstrip().endswith("OK: every object's normals are within tolerance")


def test_copied_examples_keep_a_working_schema(installed, tmp_path):
    _run(installed / "eggscene", "scenes", tmp_path / "lab", cwd=tmp_path)
    first = (tmp_path / "lab" / "teapot.yaml").read_text().splitlines()[0]
    assert first == "# yaml-language-server: $schema=eggscene.schema.json"
    assert (tmp_path / "lab" / "eggscene.schema.json").is_file()
    _run(installed / "eggscene", "check", *sorted((tmp_path / "lab").glob("*.yaml")),
         cwd=tmp_path)  # fmt: skip


def test_pyproject_lists_every_package():
    """Listed by hand (two come from outside eggscene/): a new sub-package must be added."""
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])  # fmt: skip
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for p in ROOT.glob("eggscene/**/__init__.py")}  # fmt: skip
    assert found <= listed and listed - found == {"eggscene.examples", "eggscene.reference"}
