"""Ctrl+S's write-back, without a window: only the dragged numbers change in the file."""

from __future__ import annotations

import difflib
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from eggscene.app.controllers import SceneControls
from eggscene.app.input import InputMap
from eggscene.app.save import save
from eggscene.config.loader import load_scene

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml"


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    path = tmp_path / "two_lights.yaml"
    shutil.copy(SCENE, path)
    return path


def _changed_lines(before: str, after: str) -> list[str]:
    return [line for line in difflib.ndiff(before.splitlines(), after.splitlines())
            if line[:1] in "+-"]  # fmt: skip


def test_a_dragged_azimuth_is_written_and_nothing_else(copy: Path):
    text = copy.read_text()
    controls = SceneControls.from_scene(load_scene(copy))
    InputMap(controls).drag(33, 0, ["left"])  # in front: 45 - 16.5
    saved = save(copy, text, controls)
    assert saved.written, saved.message
    after = copy.read_text()
    assert _changed_lines(text, after) == [
        "-     orbit: {radius: 10, azimuth: 45, elevation: 20}",
        "+     orbit: {radius: 10, azimuth: 28.5, elevation: 20}",
    ]
    reloaded = SceneControls.from_scene(load_scene(copy))
    assert reloaded.lights["blue"].azimuth == controls.lights["blue"].azimuth  # exactly
    check = subprocess.run([sys.executable, "-m", "eggscene", "check", str(copy)],
                           capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 0, check.stdout + check.stderr


def test_the_camera_and_angles_rounded_to_four_decimals(copy: Path):
    text = copy.read_text()
    controls = SceneControls.from_scene(load_scene(copy))
    inputs = InputMap(controls)
    inputs.drag(7, 3, ["right"])  # behind: 200 + 3.5, -10 + 1.5
    controls.lights["yellow"].azimuth += 1e-7
    inputs.drag(20, 0, ["middle"])
    inputs.drag(10, 0, ["middle"], pan=True, height=800)
    saved = save(copy, text, controls)
    after = copy.read_text()
    assert "azimuth: 203.5, elevation: -8.5}" in after
    assert "# Fig. 6-7 (task 2)" in after and after.index("title:") < after.index("camera:")
    eye = load_scene(copy).camera.eye
    assert all(round(v, 4) == v for v in eye)
    again = SceneControls.from_scene(load_scene(copy))
    assert again.camera.eye() == pytest.approx(controls.camera.eye(), abs=1e-12)
    assert again.camera.target == pytest.approx(controls.camera.target, abs=1e-12)
    assert saved.written and math.isfinite(eye[0])


def test_a_file_changed_on_disk_is_not_overwritten(copy: Path):
    text = copy.read_text()
    controls = SceneControls.from_scene(load_scene(copy))
    InputMap(controls).drag(33, 0, ["left"])
    copy.write_text(text + "# edited elsewhere\n")
    saved = save(copy, text, controls)
    assert not saved.written and "changed on disk" in saved.message
    assert copy.read_text() == text + "# edited elsewhere\n"
    assert "--set lights.blue.orbit.azimuth=28.5" in saved.set_line


def test_a_read_only_file_gives_the_set_line(copy: Path, monkeypatch: pytest.MonkeyPatch):
    text = copy.read_text()
    controls = SceneControls.from_scene(load_scene(copy))
    InputMap(controls).drag(33, 0, ["left"])
    copy.chmod(0o444)
    if os.access(copy, os.W_OK):  # root: access() says yes to every file; say no as a user's
        monkeypatch.setattr("eggscene.app.save.os.access", lambda path, mode: False)
    saved = save(copy, text, controls)
    assert not saved.written and "read-only" in saved.message
    assert saved.set_line == f"eggscene run {copy} --set lights.blue.orbit.azimuth=28.5"


def test_nothing_dragged_writes_nothing(copy: Path):
    text = copy.read_text()
    saved = save(copy, text, SceneControls.from_scene(load_scene(copy)))
    assert not saved.written and copy.read_text() == text
