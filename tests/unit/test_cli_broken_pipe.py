"""A reader that stops early (`eggscene shader S | head`) ends the command quietly: no
BrokenPipeError traceback, no "Exception ignored" at exit, status 141 as for SIGPIPE."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from eggscene.cli import EXIT_BROKEN_PIPE

ROOT = Path(__file__).parents[2]
SCENE = str(ROOT / "scenes" / "two_lights.yaml")
SCENES = [str(p) for p in sorted((ROOT / "scenes").glob("*.yaml"))]


def _into_a_closed_pipe(*args: str) -> subprocess.CompletedProcess[str]:
    """Run `eggscene ARGS` with stdout a pipe whose reading end is already closed: its first
    write fails with EPIPE, every time (no race with a reader's exit)."""
    read, write = os.pipe()
    os.close(read)
    try:
        return subprocess.run(
            [sys.executable, "-m", "eggscene", *args],
            stdout=write,
            stderr=subprocess.PIPE,
            text=True,
            cwd=ROOT,
            timeout=60,
        )
    finally:
        os.close(write)


@pytest.mark.parametrize(
    "args",
    [
        ["shader", SCENE],
        ["shader", SCENE, "--preprocessed", "--stage", "fragment"],
        ["check", *SCENES],
    ],
    ids=lambda args: " ".join(a if "/" not in a else Path(a).name for a in args[:3]),
)
def test_closed_stdout_ends_quietly_with_141(args):
    result = _into_a_closed_pipe(*args)
    assert result.stderr == ""
    assert result.returncode == EXIT_BROKEN_PIPE == 141


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["shader", "--help"]], ids=" ".join)
def test_help_and_version_into_a_closed_pipe_end_quietly(args):
    """argparse itself drops a failed write of its help (status 0); nothing may follow."""
    result = _into_a_closed_pipe(*args)
    assert result.stderr == ""
    assert result.returncode in (0, EXIT_BROKEN_PIPE)


def test_a_real_pipe_into_head():
    """What a user types; eggscene's own status is 0 (head read slowly) or 141."""
    script = (
        f"{sys.executable} -m eggscene shader {SCENE} | head -1; "
        'echo "status ${PIPESTATUS[0]}" >&2'
    )
    result = subprocess.run(
        ["bash", "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=60
    )
    assert result.stdout.startswith("// ") and result.stdout.count("\n") == 1
    assert result.stderr in ("status 0\n", "status 141\n"), result.stderr


def test_errors_still_reach_stderr_when_stdout_is_closed(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera: {fov_y: 0}\n")
    result = _into_a_closed_pipe("check", str(bad))
    assert result.returncode == 1
    assert "camera.fov_y: 0 is out of range" in result.stderr and "Traceback" not in result.stderr
