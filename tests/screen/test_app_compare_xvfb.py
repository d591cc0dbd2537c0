"""`eggscene run --compare` on a real (virtual) screen: Xvfb, real X input through xdotool.

The window is two_lights.yaml at 400 x 200, split into two 200 x 200 sides: the left the
scene, the right the scene with `lighting.model=blinn`. With the HUD and the markers off
(H, L) each side is its own picture, which `eggscene render` of that side draws; a left drag
moves the blue light on both sides; C swaps to the wipe, whose divider the mouse moves.

Skipped only when the Xvfb binary is missing (CI installs xvfb, xdotool and x11-utils).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from eggscene.gl import headless
from tools import xscreen

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "two_lights.yaml"
WIDTH, HEIGHT = 400, 200
SIZE = f"window.size=[{WIDTH},{HEIGHT}]"
COMPARE = "lighting.model=blinn"
BLUE, RED = 2, 0
AMBIENT = 51  # two lights' ambient 0.1 on ka = 1


@pytest.fixture(scope="module")
def xdisplay() -> Iterator[str]:
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt install xvfb): no X screen to open the app on")
    xscreen.require_tools()
    server, display = xscreen.start_xvfb("1024x768x24")
    try:
        yield display
    finally:
        xscreen.stop(server)


class Compared:
    """One `eggscene run --compare` process on the display, HUD and markers off."""

    def __init__(self, display: str, scene: Path, logs: Path) -> None:
        self.display = display
        self.err_path, self.out_path = logs / "app.err", logs / "app.out"
        self._logs = (self.out_path.open("w"), self.err_path.open("w"))
        self.process = subprocess.Popen(
            [sys.executable, "-m", "eggscene", "run", str(scene), f"--set={SIZE}",
             f"--compare={COMPARE}"],
            cwd=ROOT, env=xscreen.display_env(display), stdout=self._logs[0],
            stderr=self._logs[1],
        )  # fmt: skip
        self.window = xscreen.find_window(display, load_scene(scene).title, alive=self.alive)
        self.x, self.y, *size = xscreen.geometry(display, self.window)
        assert tuple(size) == (WIDTH, HEIGHT)
        self.wait_for(lambda i: (i[:, 100:] > AMBIENT - 5).any(axis=2).sum() > 2000, "both eggs")
        self.xdotool("mousemove", "--window", self.window, WIDTH // 4, HEIGHT // 2)
        self.xdotool("windowfocus", "--sync", self.window)
        before = self.grab()
        self.key("h")
        self.key("l")
        self.wait_for(lambda i: not np.array_equal(i, before) and _white(i[:60]) == 0,
                      "the HUD and the markers off")  # fmt: skip

    def alive(self) -> None:
        assert self.process.poll() is None, f"the app exited:\n{self.err_path.read_text()}"

    def xdotool(self, *args: object) -> str:
        return xscreen.xdotool(self.display, *args)

    def key(self, name: str) -> None:
        self.xdotool("key", "--clearmodifiers", name)

    def grab(self) -> np.ndarray:
        return xscreen.grab(self.display, (self.x, self.y, WIDTH, HEIGHT))

    def wait_for(self, condition: Callable[[np.ndarray], bool], what: str,
                 timeout: float = 15) -> np.ndarray:  # fmt: skip
        image = xscreen.wait_for_grab(self.grab, condition, timeout, True, alive=self.alive)
        if image is None:
            pytest.fail(f"the window did not show {what}:\n{self.err_path.read_text()}")
        return image

    def drag(self, button: int, dx: int, dy: int, steps: int = 12) -> None:
        moves: list[object] = []
        for _ in range(steps):
            moves += ["mousemove_relative", "--", dx // steps, dy // steps, "sleep", "0.02"]
        self.xdotool("mousemove", "--window", self.window, WIDTH // 4, HEIGHT // 2,
                     "mousedown", button, "sleep", "0.05", *moves, "mouseup", button)

    def close(self) -> None:
        xscreen.stop(self.process)
        for log in self._logs:
            log.close()


def _white(image: np.ndarray) -> int:
    """Light grey-to-white pixels: the HUD's text (the eggs are never white)."""
    return int(((image.min(axis=2) > 150) & (np.ptp(image, axis=2) < 40)).sum())


@pytest.fixture
def app(xdisplay: str, tmp_path: Path) -> Iterator[Compared]:
    scene = tmp_path / "two_lights.yaml"
    shutil.copy(SCENE, scene)
    running = Compared(xdisplay, scene, tmp_path)
    try:
        yield running
    finally:
        running.close()


def _side(overrides: list[str]) -> np.ndarray:
    scene = load_scene(SCENE, [f"window.size=[{WIDTH // 2},{HEIGHT}]", *overrides])
    return headless.render(scene).astype(int)


def _highlight(channel: np.ndarray) -> np.ndarray:
    """(row, column) centroid of the brightest 5 % of the lit range of one channel."""
    peak = channel.max()
    rows, cols = np.nonzero(channel >= peak - 0.05 * (peak - AMBIENT))
    return np.array([rows.mean(), cols.mean()])


def test_each_half_is_its_own_render(app: Compared):
    image = app.grab().astype(int)
    left, right = image[:, : WIDTH // 2], image[:, WIDTH // 2 :]
    assert not np.array_equal(left, right)  # phong and blinn highlights differ
    for shown, expected in ((left, _side([])), (right, _side([COMPARE]))):
        # The window's GLX context and render's EGL one are the same Mesa: measured, 0 pixels
        # differ on the left and 1 by 1 level on the right (of 40,000)
        differ = np.abs(shown - expected).max(axis=2)
        assert differ.max() <= 1 and (differ > 0).sum() <= 5, f"{(differ > 0).sum()} pixels " \
            f"differ, by up to {differ.max()}"


def test_a_drag_moves_the_blue_light_on_both_sides(app: Compared):
    before = app.grab().astype(int)
    app.drag(1, 120, 0)  # the blue light's azimuth, by 60 degrees
    after = app.wait_for(lambda i: not np.array_equal(i, before), "the drag").astype(int)
    for name, cols in (("left", slice(0, WIDTH // 2)), ("right", slice(WIDTH // 2, WIDTH))):
        moved = _highlight(after[:, cols, BLUE]) - _highlight(before[:, cols, BLUE])
        assert moved[1] > 8, f"{name}: blue highlight moved by {moved} px (row, column)"
        assert np.array_equal(after[:, cols, RED], before[:, cols, RED]), f"{name}: yellow moved"


def test_c_swaps_to_a_wipe_whose_divider_follows_the_mouse(app: Compared):
    split = app.grab()
    app.key("c")
    app.xdotool("mousemove", "--window", app.window, 100, HEIGHT // 2)
    wipe = app.wait_for(lambda i: not np.array_equal(i, split) and _white(i[:, 99:101]) > 100,
                        "the wipe's divider at x = 100")  # fmt: skip
    whole_left, whole_right = _side_full([]), _side_full([COMPARE])
    top = slice(0, HEIGHT - 40)  # above the message that names the mode, for a few seconds
    def near(a: np.ndarray, b: np.ndarray) -> bool:  # as each half of the split
        differ = np.abs(a.astype(int) - b).max(axis=2)
        return differ.max() <= 1 and (differ > 0).sum() <= 5

    assert near(wipe[top, :98], whole_left[top, :98])  # the scene left of the divider,
    assert near(wipe[top, 102:], whole_right[top, 102:])  # the compared one beyond it
    app.xdotool("mousemove", "--window", app.window, 300, HEIGHT // 2)
    app.wait_for(lambda i: _white(i[top, 299:301]) > 100 and _white(i[top, 99:101]) == 0,
                 "the divider moved to x = 300")  # fmt: skip
    app.key("c")
    app.wait_for(lambda i: np.array_equal(i[top], split[top]), "the split again")


def _side_full(overrides: list[str]) -> np.ndarray:
    """The side drawn over the whole window (the wipe's)."""
    return headless.render(load_scene(SCENE, [SIZE, *overrides])).astype(int)


def test_a_picked_point_is_explained_on_both_sides_in_two_columns(app: Compared):
    app.xdotool("mousemove", "--window", app.window, WIDTH // 4, HEIGHT // 2, "keydown", "ctrl",
                "click", "1", "keyup", "ctrl")  # the left egg's middle
    deadline = time.monotonic() + 30  # a hang guard only
    while "end of panel" not in app.out_path.read_text():
        app.alive()
        assert time.monotonic() < deadline, f"no panel:\n{app.out_path.read_text()}"
        time.sleep(0.1)
    text = app.out_path.read_text()
    panel = text[text.index("panel:"):text.index("end of panel")].splitlines()
    head = next(line for line in panel if line.startswith("left: the scene"))
    assert head.rstrip().endswith(f"right: {COMPARE}")
    column = head.index("right:")
    left = "\n".join(line[:column] for line in panel)
    right = "\n".join(line[column:] for line in panel)
    assert "model phong" in left and "R.V" in left and "N.H" not in left
    assert "model blinn" in right and "N.H" in right and "R.V" not in right
