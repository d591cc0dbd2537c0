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


# --- save-back that keeps what it did not change (issue 24: anchors, links, CRLF, modes) ---

ANCHORED = SCENE.read_text().replace(
    "    orbit: {radius: 10, azimuth: 45, elevation: 20}",
    "    orbit: &shared {radius: 10, azimuth: 45, elevation: 20}",
).replace("    orbit: {radius: 12, azimuth: 200, elevation: -10}", "    orbit: *shared")
MERGED = SCENE.read_text().replace(
    "    orbit: {radius: 10, azimuth: 45, elevation: 20}",
    "    orbit: &base {radius: 10, azimuth: 45, elevation: 20}",
).replace("    orbit: {radius: 12, azimuth: 200, elevation: -10}",
          "    orbit: {<<: *base, radius: 12}")  # fmt: skip


def _dragged(path: Path, button: str = "left", dx: int = 33, dy: int = 0) -> SceneControls:
    controls = SceneControls.from_scene(load_scene(path))
    InputMap(controls).drag(dx, dy, [button])
    return controls


def test_a_value_shared_through_an_anchor_is_refused_not_changed_twice(tmp_path: Path):
    path = tmp_path / "s.yaml"
    path.write_text(ANCHORED)
    saved = save(path, ANCHORED, _dragged(path))
    assert not saved.written and "shared through a YAML anchor" in saved.message
    assert path.read_text() == ANCHORED and "--set lights.blue.orbit.azimuth=" in saved.set_line


def test_a_merged_value_is_written_as_the_lights_own_key(tmp_path: Path):
    path = tmp_path / "s.yaml"
    path.write_text(MERGED)
    controls = _dragged(path, "right", 7, 0)  # yellow's azimuth, 45 from the merge
    saved = save(path, MERGED, controls)
    assert saved.written, saved.message
    after = load_scene(path)
    blue, yellow = (next(x for x in after.lights if x.name == n) for n in ("blue", "yellow"))
    assert math.degrees(blue.orbit.azimuth) == pytest.approx(45)  # the anchor's own: as it was
    assert yellow.orbit.azimuth == pytest.approx(controls.lights["yellow"].azimuth)
    assert _changed_lines(MERGED, path.read_text()) == [
        "-     orbit: {<<: *base, radius: 12}",
        "+     orbit: {azimuth: 41.5, <<: *base, radius: 12}",
    ]


def test_a_symlinked_scene_is_written_through_the_link(tmp_path: Path):
    target = tmp_path / "real.yaml"
    shutil.copy(SCENE, target)
    link = tmp_path / "link.yaml"
    link.symlink_to(target)
    text = link.read_text()
    saved = save(link, text, _dragged(link))
    assert saved.written, saved.message
    assert link.is_symlink() and "azimuth: 28.5" in target.read_text()


def test_a_file_changed_to_non_utf8_is_changed_on_disk_not_a_traceback(copy: Path):
    text = copy.read_text()
    controls = _dragged(copy)
    copy.write_bytes(b"title: caf\xe9\n")
    saved = save(copy, text, controls)
    assert not saved.written and "changed on disk" in saved.message


def test_crlf_flow_lists_and_odd_indentation_stay_as_written(tmp_path: Path):
    text = (SCENE.read_text().replace("  eye: [0, 0, 20]", "  eye:\n     - 0\n     - 0\n     - 20")
            .replace("\n", "\r\n"))  # fmt: skip
    path = tmp_path / "s.yaml"
    path.write_bytes(text.encode())
    controls = _dragged(path)
    InputMap(controls).drag(20, 0, ["middle"])  # the camera too
    saved = save(path, text, controls)
    assert saved.written, saved.message
    after = path.read_bytes().decode()
    assert after.count("\r\n") == text.count("\r\n") and "\n" not in after.replace("\r\n", "")
    changed = _changed_lines(text, after)
    assert all("azimuth" in line or line.strip("+- \r").replace(".", "").replace("-", "")
               .isdigit() for line in changed), changed  # fmt: skip
    assert len(changed) == 2 * 3  # the orbit's line and two of the eye's three numbers


def test_a_read_only_file_is_respected_even_as_root(copy: Path):
    text = copy.read_text()
    controls = _dragged(copy)
    copy.chmod(0o444)
    saved = save(copy, text, controls)  # no monkeypatch: root's os.access would say yes
    assert not saved.written and "read-only" in saved.message
    assert saved.set_line == f"eggscene run {copy} --set lights.blue.orbit.azimuth=28.5"
    assert copy.read_text() == text
