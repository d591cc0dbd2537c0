"""`python -m tools.window_shot`: the real window under Xvfb, grabbed into a PNG."""

from __future__ import annotations

import os
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tools import window_shot, xscreen

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt install xvfb)")
def test_the_shot_is_the_window_with_its_hud(tmp_path: Path, capsys: pytest.CaptureFixture):
    out = tmp_path / "shot.png"
    status = window_shot.main(
        [str(ROOT / "scenes" / "two_lights.yaml"), "-o", str(out), "--size", "320x240"]
    )
    assert status == 0
    assert capsys.readouterr().out.strip() == f"{out}: 320x240"
    image = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert image.shape == (240, 320, 3)
    top = image[:40, :160]  # the HUD's title line: grey-white text
    assert ((top.min(axis=2) > 150) & (np.ptp(top, axis=2) < 40)).sum() > 50
    middle = image[80:200, 110:210]  # the egg, lit blue on its right
    assert middle[..., 2].max() > 150


@pytest.mark.parametrize(
    ("size", "message"),
    [
        ("big", "expected WIDTHxHEIGHT, e.g. 800x600, not 'big'"),
        ("5x5", "size 5x5 out of range: each side 16..8192"),
        ("16x8193", "size 16x8193 out of range: each side 16..8192"),
    ],
)
def test_a_bad_size_is_a_usage_error(size: str, message: str, capsys: pytest.CaptureFixture):
    with pytest.raises(SystemExit) as exit_:
        window_shot.main([str(ROOT / "scenes" / "two_lights.yaml"), "-o", "x.png", "--size", size])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.count("error:") == 1  # after argparse's usage lines
    last = err.strip().splitlines()[-1]
    assert last == f"python -m tools.window_shot: error: argument --size: {message}"


def _one_line_error(argv: list[str], capsys: pytest.CaptureFixture) -> str:
    """main(argv)'s stderr, after checking that it returned 1 and said one line, no more."""
    assert window_shot.main(argv) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    return lines[0]


def test_a_missing_scene_is_one_line_and_status_1(tmp_path: Path, capsys: pytest.CaptureFixture):
    missing = tmp_path / "nowhere.yaml"
    line = _one_line_error([str(missing), "-o", str(tmp_path / "x.png")], capsys)
    assert line == f"{missing}: no such file"
    assert not (tmp_path / "x.png").exists()


def test_a_broken_scene_is_located_and_status_1(tmp_path: Path, capsys: pytest.CaptureFixture):
    broken = tmp_path / "broken.yaml"
    broken.write_text(
        (ROOT / "scenes" / "two_lights.yaml").read_text().replace("color:", "colr:", 1)
    )
    line = _one_line_error([str(broken), "-o", str(tmp_path / "x.png")], capsys)
    assert re.fullmatch(
        rf"{re.escape(str(broken))}:\d+:\d+: lights\[0\]\.colr: unknown key.*", line
    )


def test_a_bad_override_is_located_and_status_1(tmp_path: Path, capsys: pytest.CaptureFixture):
    scene = str(ROOT / "scenes" / "two_lights.yaml")
    line = _one_line_error(
        [scene, "-o", str(tmp_path / "x.png"), "--set", "camera.fov_y=-5"], capsys
    )
    assert line.startswith("--set camera.fov_y=-5:1:1: camera.fov_y: -5 is out of range")


def test_xvfb_that_never_answers_fails_within_its_timeout(tmp_path: Path, monkeypatch):
    """-displayfd's pipe is read with a deadline: an Xvfb that hangs does not hang the tool."""
    fake = tmp_path / "Xvfb"
    fake.write_text("#!/bin/sh\necho waiting for nothing >&2\nexec sleep 60\n")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    start = time.monotonic()
    with pytest.raises(xscreen.XScreenError, match=r"\(no display in 1 s\):\nwaiting for nothing"):
        xscreen.start_xvfb(timeout=1)
    assert time.monotonic() - start < 5


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt install xvfb)")
def test_an_app_that_exits_is_reported_with_its_stderr(tmp_path: Path):
    """The app's stderr goes to a file, whose tail the error carries."""
    missing = tmp_path / "gone.yaml"  # loaded fine by the caller, gone by the time the app runs
    with pytest.raises(xscreen.XScreenError) as error:
        window_shot.shoot(missing, "any title", [])
    assert str(error.value) == f"the app exited with status 1:\n{missing}: no such file"


def test_a_flat_window_is_not_a_frame_yet():
    black = np.zeros((150, 200, 3), int)
    assert not window_shot.shows_a_frame(black)
    assert not window_shot.shows_a_frame(black + (21, 31, 42))
    black[5, 7] = (200, 200, 200)  # a pixel of HUD text
    assert window_shot.shows_a_frame(black)
