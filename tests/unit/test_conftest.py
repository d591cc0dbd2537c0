"""tests/conftest.py's own rule: with EGGSCENE_NO_SKIPS=1 (CI) a skipped test fails."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

TESTS = """
import pytest

def test_skips():
    pytest.skip("no widget here")

@pytest.mark.skipif(True, reason="marked off")
def test_marked():
    pass

@pytest.mark.xfail(reason="a known bug")
def test_known_bug():
    assert False

def test_runs():
    pass
"""


SKIPPED_MODULE = """
import pytest

pytest.importorskip("no_such_module_here")


def test_never_collected():
    pass
"""


def _run(tmp_path: Path, no_skips: str, *files: str) -> subprocess.CompletedProcess:
    (tmp_path / "pytest.ini").write_text("[pytest]\n")
    (tmp_path / "conftest.py").write_text((ROOT / "tests" / "conftest.py").read_text())
    (tmp_path / "test_some.py").write_text(TESTS)
    (tmp_path / "test_skipped_module.py").write_text(SKIPPED_MODULE)
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *files],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env={**os.environ, "EGGSCENE_NO_SKIPS": no_skips, "PYTHONPATH": str(ROOT)},
        timeout=120,
    )


def test_a_skip_fails_the_run_when_no_skips_are_allowed(tmp_path: Path):
    result = _run(tmp_path, "1", "test_some.py")
    assert result.returncode == 1, result.stdout
    assert "1 failed, 1 passed, 1 xfailed, 1 error" in result.stdout
    assert "skipped (Skipped: no widget here), but EGGSCENE_NO_SKIPS=1 allows no skips" in (
        result.stdout
    )


def test_a_module_skipped_at_import_fails_the_run_too(tmp_path: Path):
    result = _run(tmp_path, "1", "test_skipped_module.py")
    assert result.returncode != 0, result.stdout  # a collection error: pytest stops, status 2
    assert "ERROR collecting test_skipped_module.py" in result.stdout
    assert "no_such_module_here" in result.stdout and "allows no skips" in result.stdout


def test_skips_are_skips_otherwise(tmp_path: Path):
    result = _run(tmp_path, "0")
    assert result.returncode == 0, result.stdout
    assert "1 passed, 3 skipped, 1 xfailed" in result.stdout
