"""The Gradescope autograder that `eggscene grade --autograder DIR` writes, run end to end on a
fake /autograder tree (EGGSCENE_AUTOGRADER_ROOT): setup.sh with apt-get, python3 and pip
replaced by stubs on PATH that record their arguments (no network, no root), then
run_autograder from where Gradescope copies it, with the venv's python that setup.sh made.

Gradescope's layout and results.json, from its specification
(https://gradescope-autograders.readthedocs.io/en/latest/specs/): the zip's files in
/autograder/source, run_autograder copied to /autograder/run_autograder and run from
/autograder, the submission in /autograder/submission, the results written to
/autograder/results/results.json: `score`, `output`, `visibility` and `tests`, each with
`name`, `score`, `max_score`, `status` (passed / failed), `output` and `visibility`."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

pytest.importorskip("eggscene.gl.headless", reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.cli import main  # noqa: E402
from eggscene.grade.mistakes import IDS  # noqa: E402

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"
GOOD = CORPUS / "correct" / "plain.glsl"
AMBIENT = CORPUS / "mistakes" / "ambient.plain.glsl"
MESA = ("libegl1", "libegl-mesa0", "libgl1-mesa-dri", "libgles2", "libgl1")
VISIBILITY = {"hidden", "after_due_date", "after_published", "visible"}

RECORD = '#!/usr/bin/env bash\nprintf "%s\\n" "$(basename "$0") $*" >> "$STUB_LOG"\n'
# python3 / python3.11: `-c` is setup.sh's version test (STUB_OLD=1: older than 3.11);
# `-m venv DIR` makes a venv whose python is this test's and whose pip records
PYTHON = RECORD + """\
if [ "$1" = -c ]; then exit "${STUB_OLD:-0}"; fi
if [ "$1" = -m ] && [ "$2" = venv ]; then
    mkdir -p "$3/bin"
    printf '#!/usr/bin/env bash\\nexec %s "$@"\\n' "$STUB_REAL_PYTHON" > "$3/bin/python"
    printf '%s' "$STUB_RECORD" > "$3/bin/pip"
    chmod +x "$3/bin/python" "$3/bin/pip"
fi
"""


def _stubs(folder: Path) -> Path:
    folder.mkdir()
    for name, text in (("apt-get", RECORD), ("python3", PYTHON), ("python3.11", PYTHON)):
        (folder / name).write_text(text)
        (folder / name).chmod(0o755)
    return folder


def _tree(tmp_path: Path) -> Path:
    """/autograder as Gradescope builds it: the zip's files in source/."""
    root = tmp_path / "autograder"
    assert main(["grade", "--autograder", str(root / "source")]) == 0
    (root / "submission").mkdir()
    return root


def _setup(tmp_path: Path, root: Path, old_python: bool = False) -> list[str]:
    """Run source/setup.sh on the stubs; the commands it ran, one line each."""
    log = tmp_path / "stubs.log"
    env = {**os.environ, "PATH": f"{_stubs(tmp_path / 'bin')}{os.pathsep}{os.environ['PATH']}",
           "EGGSCENE_AUTOGRADER_ROOT": str(root), "STUB_LOG": str(log),
           "STUB_OLD": "1" if old_python else "0", "STUB_REAL_PYTHON": shlex.quote(sys.executable),
           "STUB_RECORD": RECORD}  # fmt: skip
    env.pop("EGGSCENE_AUTOGRADER_PYTHON", None)
    done = subprocess.run(["bash", str(root / "source" / "setup.sh")], env=env, cwd=root,
                          capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr
    return log.read_text().splitlines()


def _run_autograder(root: Path) -> dict:
    """Gradescope's run: run_autograder copied to the root and run from there."""
    shutil.copy(root / "source" / "run_autograder", root / "run_autograder")
    env = {**os.environ, "EGGSCENE_AUTOGRADER_ROOT": str(root)}
    env.pop("EGGSCENE_AUTOGRADER_PYTHON", None)  # the venv setup.sh made
    done = subprocess.run([str(root / "run_autograder")], env=env, cwd=root,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads((root / "results" / "results.json").read_text())


def _valid(results: dict) -> None:
    """results.json as Gradescope's specification has it."""
    assert isinstance(results["score"], float | int) and 0 <= results["score"] <= 100
    assert results["visibility"] in VISIBILITY
    for test in results["tests"]:
        assert set(test) == {"name", "score", "max_score", "status", "output", "visibility"}
        assert test["status"] in {"passed", "failed"} and test["visibility"] in VISIBILITY
        assert test["score"] == (test["max_score"] if test["status"] == "passed" else 0)


def test_setup_installs_mesa_python_and_eggscene_and_run_autograder_grades(tmp_path):
    root = _tree(tmp_path)
    ran = _setup(tmp_path, root)
    venv = root / "venv"
    assert ran == [
        "apt-get update",
        "apt-get install -y --no-install-recommends python3 python3-venv python3-pip "
        + " ".join(MESA),
        "python3 -c import sys; sys.exit(sys.version_info < (3, 11))",
        f"python3 -m venv {venv}",
        "pip install --upgrade pip",
        f"pip install eggscene=={metadata.version('eggscene')}",
    ]
    shutil.copy(GOOD, root / "submission" / "good.glsl")
    shutil.copy(AMBIENT, root / "submission" / "ambient.glsl")
    results = _run_autograder(root)
    _valid(results)
    names = [t["name"] for t in results["tests"]]
    assert names == [f"{f}.glsl: {m}" for f in ("ambient", "good") for m in IDS]
    failed = [t["name"].rsplit(": ", 1)[1] for t in results["tests"] if t["status"] == "failed"]
    assert failed[:1] == ["ambient"]
    assert 50 < results["score"] < 100  # the mean of 100 and the ambient file's score


def test_on_ubuntu_22_04_setup_installs_python_3_11(tmp_path):
    root = _tree(tmp_path)
    ran = _setup(tmp_path, root, old_python=True)
    assert "apt-get install -y --no-install-recommends python3.11 python3.11-venv" in ran
    assert f"python3.11 -m venv {root / 'venv'}" in ran
    assert f"python3 -m venv {root / 'venv'}" not in ran


def test_a_wheel_in_the_zip_is_installed_instead_of_pypis(tmp_path):
    root = _tree(tmp_path)
    wheel = root / "source" / "eggscene-0.1.0-py3-none-any.whl"
    wheel.write_bytes(b"")
    ran = _setup(tmp_path, root)
    assert ran[-1] == f"pip install {wheel}"


def test_a_link_out_of_the_submission_is_not_graded(tmp_path):
    root = _tree(tmp_path)
    _setup(tmp_path, root)
    answer = root / "source" / "answer.glsl"  # an instructor's file on the image
    shutil.copy(GOOD, answer)
    os.symlink(answer, root / "submission" / "mine.glsl")
    results = _run_autograder(root)
    _valid(results)
    assert results["score"] == 0
    assert "not graded: it is" in results["output"] and "outside the submission" in \
        results["output"]
    assert {t["status"] for t in results["tests"]} == {"failed"}
