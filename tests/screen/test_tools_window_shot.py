"""`python -m tools.window_shot`: the real window under Xvfb, grabbed into a PNG."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

from tools import window_shot, xscreen

ROOT = Path(__file__).resolve().parents[2]
NEEDS_XVFB = pytest.mark.skipif(
    shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt install xvfb)"
)
# A file or descriptor left open on some path is an error here, not a warning in the summary.
pytestmark = pytest.mark.filterwarnings(
    "error::ResourceWarning", "error::pytest.PytestUnraisableExceptionWarning"
)


@NEEDS_XVFB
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
    assert line.startswith("--set #1: camera.fov_y: -5 is out of range")


def test_xvfb_that_never_answers_is_waited_for_no_longer_than_its_timeout(
    tmp_path: Path, monkeypatch
):
    """-displayfd's pipe is read with a deadline: an Xvfb that hangs does not hang the tool.
    The waits asked of select() are counted (they add up to at most the timeout), not timed."""
    _fake(tmp_path, monkeypatch, "Xvfb", "#!/bin/sh\necho waiting for nothing >&2\nexec sleep 60\n")
    waits = []

    def select(read: list, write: list, error: list, timeout: float) -> tuple:
        waits.append(timeout)
        return real.select(read, write, error, timeout)

    real = xscreen.select
    monkeypatch.setattr(xscreen, "select", SimpleNamespace(select=select))
    before = _descriptors()
    with pytest.raises(xscreen.XScreenError, match=r"\(no display in 1 s\):\nwaiting for nothing"):
        xscreen.start_xvfb(timeout=1)
    assert waits and sum(waits) <= 1, waits
    assert _descriptors() == before  # the pipe and the log closed


def _fake(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str, script: str) -> None:
    """A program `name` running the shell `script`, first on PATH."""
    fake = tmp_path / name
    fake.write_text(script)
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")


def _descriptors() -> int:
    return len(os.listdir("/proc/self/fd"))


def test_xvfb_that_cannot_be_run_leaks_no_descriptor(tmp_path: Path, monkeypatch):
    _fake(tmp_path, monkeypatch, "Xvfb", "#!/nonexistent/interpreter\n")
    before = _descriptors()
    with pytest.raises(xscreen.XScreenError, match=r"^Xvfb could not be started: .*No such file"):
        xscreen.start_xvfb(timeout=1)
    assert _descriptors() == before


def test_xvfb_interrupted_while_starting_is_stopped(tmp_path: Path, monkeypatch):
    """^C while waiting for the display number: the server goes, the pipe and log close."""
    pid_file = tmp_path / "pid"
    _fake(tmp_path, monkeypatch, "Xvfb", f"#!/bin/sh\necho $$ > {pid_file}\nexec sleep 60\n")

    def interrupted(read: int, timeout: float) -> tuple[bytes, bool]:
        deadline = time.monotonic() + 30  # a guard against a hang only
        while not pid_file.exists() or not pid_file.read_text().strip():
            assert time.monotonic() < deadline
            time.sleep(0.01)
        raise KeyboardInterrupt

    monkeypatch.setattr(xscreen, "_read_display", interrupted)
    before = _descriptors()
    with pytest.raises(KeyboardInterrupt):
        xscreen.start_xvfb(timeout=10)
    assert _descriptors() == before
    with pytest.raises(ProcessLookupError):  # stopped and reaped
        os.kill(int(pid_file.read_text()), 0)


def test_a_failing_xdotool_is_an_xscreen_error_with_its_stderr(tmp_path: Path, monkeypatch):
    _fake(tmp_path, monkeypatch, "xdotool", "#!/bin/sh\necho 'X Error: BadWindow' >&2\nexit 1\n")
    with pytest.raises(xscreen.XScreenError) as error:
        xscreen.geometry(":4093", "12345")
    message = "xdotool getwindowgeometry --shell 12345 failed with status 1:\nX Error: BadWindow"
    assert str(error.value) == message
    assert xscreen.xdotool(":4093", "search", "x", check=False) == ""


def test_an_xdotool_that_hangs_is_stopped_at_the_callers_deadline(tmp_path: Path, monkeypatch):
    """Each xdotool run is given what is left of the caller's deadline: the timeouts passed to
    subprocess.run add up to at most find_window's (counted, not timed)."""
    _fake(tmp_path, monkeypatch, "xdotool", "#!/bin/sh\nexec sleep 60\n")
    timeouts = []
    run = subprocess.run

    def timed_run(*args: object, timeout: float, **kwargs: object) -> object:
        timeouts.append(timeout)
        return run(*args, timeout=timeout, **kwargs)

    monkeypatch.setattr(xscreen.subprocess, "run", timed_run)
    with pytest.raises(xscreen.XScreenError, match=r"^xdotool search .* did not finish in"):
        xscreen.find_window(":4093", "a title", timeout=1)
    assert timeouts and sum(timeouts) <= 1, timeouts


@NEEDS_XVFB
def test_xdotool_and_grab_on_a_real_screen_fail_as_xscreen_errors():
    """A window that is not there (or has gone), a screen that is not there."""
    server, display = xscreen.start_xvfb("320x240x24")
    try:
        with pytest.raises(xscreen.XScreenError, match=r"^xdotool getwindowgeometry --shell 4"):
            xscreen.geometry(display, "4")
        assert xscreen.grab(display, (0, 0, 32, 24)).shape == (24, 32, 3)
    finally:
        xscreen.stop(server)
    with pytest.raises(xscreen.XScreenError, match=rf"^the screen {display} could not be grab"):
        xscreen.grab(display, (0, 0, 32, 24))


SPINNING = str(ROOT / "scenes" / "egg_yellow.yaml")  # its egg spins at 30 degrees a second


def _shot(argv: list[str], capsys: pytest.CaptureFixture) -> np.ndarray:
    """main(argv)'s PNG (its -o is argv[2]), after checking that it said so and returned 0."""
    assert window_shot.main(argv) == 0, capsys.readouterr().err
    assert capsys.readouterr().out.strip().startswith(f"{argv[2]}: ")
    return np.asarray(Image.open(argv[2]).convert("RGB")).astype(int)


def _yellow(image: np.ndarray) -> int:
    """Yellow pixels: red = green, well above blue."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return int(((r > 40) & (np.abs(r - g) < 15) & (b < r / 2)).sum())


@NEEDS_XVFB
def test_a_spinning_scene_is_shot_as_it_is(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
):
    """scenes/egg_yellow.yaml spins: at 400 x 400 it showed no two equal frames in a row in
    20 s, which a shot once waited for. The shot is the window at a moment: the wait for a
    steady frame is asked for STEADY s, once (what the waits are given is checked, not how
    long the shot took)."""
    out = str(tmp_path / "spin.png")
    steady_waits = []
    wait_for_grab = xscreen.wait_for_grab

    def counted(take, condition, timeout, settled=True, alive=lambda: None):  # noqa: ANN001, ANN202
        if settled:
            steady_waits.append(timeout)
        return wait_for_grab(take, condition, timeout, settled=settled, alive=alive)

    monkeypatch.setattr(xscreen, "wait_for_grab", counted)
    image = _shot([SPINNING, "-o", out, "--size", "400x400"], capsys)
    assert steady_waits == [window_shot.STEADY]
    assert image.shape == (400, 400, 3)
    assert window_shot.shows_a_frame(image)
    assert _yellow(image) > 2000  # the egg, lit yellow


@NEEDS_XVFB
def test_pause_shoots_a_spinning_scene_still(tmp_path: Path, capsys: pytest.CaptureFixture):
    """--pause presses Space: the shot is then one steady frame (else an XScreenError), which
    at this size the spinning scene does not give by itself."""
    out = str(tmp_path / "paused.png")
    image = _shot([SPINNING, "-o", out, "--size", "400x400", "--pause"], capsys)
    assert _yellow(image) > 2000


@NEEDS_XVFB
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


@NEEDS_XVFB
def test_pick_ctrl_clicks_and_shoots_the_panel(tmp_path: Path, capsys: pytest.CaptureFixture):
    """--pick X,Y: the shot shows the pick's panel at the bottom (the HUD is at the top); the
    plain shot has none."""
    scene = str(ROOT / "scenes" / "two_lights.yaml")
    common = ["--size", "400x400"]
    shots = {}
    for name, extra in (("plain", []), ("picked", ["--pick", "200,150"])):
        out = tmp_path / f"{name}.png"
        assert window_shot.main([scene, "-o", str(out), *common, *extra]) == 0
        shots[name] = np.asarray(Image.open(out).convert("RGB")).astype(int)
    capsys.readouterr()

    def text(image: np.ndarray) -> int:  # grey-white pixels at the bottom
        part = image[300:]
        return int(((part.min(axis=2) > 180) & (np.ptp(part, axis=2) < 40)).sum())

    assert text(shots["picked"]) > text(shots["plain"]) + 200, "the panel's text"


@NEEDS_XVFB
def test_a_pick_of_the_background_is_one_line_and_status_1(
    tmp_path: Path, capsys: pytest.CaptureFixture
):
    line = _one_line_error([str(ROOT / "scenes" / "two_lights.yaml"), "-o",
                            str(tmp_path / "x.png"), "--size", "320x240", "--pick", "3,3"],
                           capsys)  # fmt: skip
    assert line == "window_shot: --pick 3,3: pixel 3,3: the background; nothing picked"
    assert not (tmp_path / "x.png").exists()
