"""`eggscene run` on a real (virtual) screen: Xvfb, real X input through xdotool, real grabs.

Each test starts `eggscene run` as its own process on a copy of scenes/two_lights.yaml, at
400 x 400, turns the HUD and the markers off (H, L) so that a picture is the lit egg alone,
and grabs the window from the X server with Pillow (what is on the screen, not what the app
says it drew).

Why the channels can be told apart: the blue light is (0, 0, 1) and the yellow one (1, 1, 0),
and each adds only its 0.1 ambient to the other's channels. So the blue channel is the blue
light's picture (plus a constant) and the red channel the yellow light's: moving the blue
light must leave the red channel exactly as it was, and the other way round.

Skipped only when the Xvfb binary is missing (CI installs xvfb, xdotool and x11-utils).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from tools import xscreen

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "two_lights.yaml"
SIZE = 400
AMBIENT = 51  # two lights' ambient 0.1 on ka = 1: 0.2 * 255 in every channel of the egg

# -- the screen ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def xdisplay() -> Iterator[str]:
    """A fresh Xvfb server, 1024x768x24, on a display number it picks itself (-displayfd)."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt install xvfb): no X screen to open the app on")
    try:
        xscreen.require_tools()
    except xscreen.XScreenError as error:
        pytest.fail(f"{error}; Xvfb is, so this is a bug")
    try:
        server, display = xscreen.start_xvfb("1024x768x24")
    except xscreen.XScreenError as error:
        pytest.fail(str(error))
    try:
        yield display
    finally:
        xscreen.stop(server)


class App:
    """One `eggscene run` process and its window on the Xvfb display."""

    def __init__(
        self, display: str, scene: Path, logs: Path, *overrides: str, set_size: bool = True
    ) -> None:
        """`set_size`: open at SIZE x SIZE by an override; otherwise the file must say so."""
        self.display, self.scene = display, scene
        self.stdout_path, self.stderr_path = logs / "app.out", logs / "app.err"
        size = [f"--set=window.size=[{SIZE},{SIZE}]"] if set_size else []
        self._logs = (self.stdout_path.open("w"), self.stderr_path.open("w"))  # closed in close()
        try:
            self.process = subprocess.Popen(
                [sys.executable, "-m", "eggscene", "run", str(scene),
                 *size, *(f"--set={o}" for o in overrides)],
                cwd=ROOT, env=xscreen.display_env(display),
                stdout=self._logs[0], stderr=self._logs[1],
            )  # fmt: skip
        except BaseException:
            for log in self._logs:
                log.close()
            raise
        try:
            self._start()
        except BaseException:  # pytest.fail's too: no app left running, titled like the next
            self.close()
            raise

    def _start(self) -> None:
        """Find the window and wait for the egg in it; point at it and give it the focus."""
        title = load_scene(self.scene).title
        try:
            self.window = xscreen.find_window(self.display, title, alive=self.alive)
        except xscreen.XScreenError as error:
            pytest.fail(f"{error}; stderr:\n{self.stderr()}")
        self.x, self.y, *size = self.geometry()
        assert tuple(size) == (SIZE, SIZE)
        self.wait_for(
            lambda image: (image.max(axis=2) > AMBIENT - 5).sum() > 2000, "the egg", settled=False
        )
        self.xdotool("mousemove", "--window", self.window, SIZE // 2, SIZE // 2)
        self.xdotool("windowfocus", "--sync", self.window)

    def geometry(self) -> tuple[int, int, int, int]:
        """(x, y, width, height) of the window on the screen, as the X server has it."""
        return xscreen.geometry(self.display, self.window)

    def xdotool(self, *args: object) -> str:
        return xscreen.xdotool(self.display, *args)

    def alive(self) -> None:
        assert self.process.poll() is None, f"the app exited; stderr:\n{self.stderr()}"

    def grab(self, size: tuple[int, int] = (SIZE, SIZE)) -> np.ndarray:
        """(H, W, 3) int of the window's top left `size` (width, height), as the X server
        shows it."""
        return xscreen.grab(self.display, (self.x, self.y, *size))

    def wait_for(
        self,
        condition: Callable[[np.ndarray], bool],
        what: str,
        timeout: float = 10,
        settled: bool = True,
    ) -> np.ndarray:
        """The first grab that meets `condition` and (if `settled`) equals the grab before
        it, failing after `timeout` seconds."""
        image = xscreen.wait_for_grab(self.grab, condition, timeout, settled, alive=self.alive)
        if image is None:
            pytest.fail(f"the window did not show {what} in {timeout} s; stderr:\n{self.stderr()}")
        return image

    def hide_hud_and_markers(self) -> None:
        """H and L, and wait until the HUD's text and the blue light's marker are gone."""
        assert _text_pixels(self.grab()) > 200, "the HUD is on at start"
        self.key("h")
        self.key("l")
        self.wait_for(lambda image: _text_pixels(image) == 0, "the HUD turned off")
        marker = _screen_point(self.scene, "blue")
        self.wait_for(lambda image: image[marker][2] < AMBIENT, "the blue marker gone")

    def key(self, name: str) -> None:
        self.xdotool("key", "--clearmodifiers", name)

    def drag(self, button: int, dx: int, dy: int, steps: int = 12) -> None:
        """Press `button` in the middle of the window, move by (dx, dy) in steps, release."""
        moves: list[object] = []
        for _ in range(steps):
            moves += ["mousemove_relative", "--", dx // steps, dy // steps, "sleep", "0.02"]
        self.xdotool(
            "mousemove", "--window", self.window, SIZE // 2, SIZE // 2,
            "mousedown", button, "sleep", "0.05", *moves, "mouseup", button,
        )  # fmt: skip

    def stderr(self) -> str:
        return self.stderr_path.read_text()

    def stdout(self) -> str:
        return self.stdout_path.read_text()

    def close(self) -> None:
        xscreen.stop(self.process)
        for log in self._logs:
            log.close()


@pytest.fixture
def scene_copy(tmp_path: Path) -> Path:
    path = tmp_path / "two_lights.yaml"
    shutil.copy(SCENE, path)
    return path


@pytest.fixture
def start_app(xdisplay: str, scene_copy: Path, tmp_path: Path) -> Iterator[Callable[..., App]]:
    """start_app(*overrides): the app on the copy, with the HUD and the markers turned off."""
    started: list[App] = []

    def start(*overrides: str) -> App:
        running = App(xdisplay, scene_copy, tmp_path, *overrides)
        started.append(running)
        running.hide_hud_and_markers()
        return running

    try:
        yield start
    finally:
        for running in started:
            running.close()


@pytest.fixture
def app(start_app: Callable[..., App]) -> App:
    return start_app()


# -- what a picture shows ------------------------------------------------------------------


def _screen_point(scene_path: Path, light: str) -> tuple[int, int]:
    """(row, column) where the file's `light` is projected in the window."""
    scene = load_scene(scene_path)
    (position,) = (x.world_position() for x in scene.lights if x.name == light)
    clip = scene.camera.projection_matrix(1.0) @ scene.camera.view_matrix() @ [*position, 1]
    x, y = clip[:2] / clip[3]
    return int((1 - y) / 2 * SIZE), int((x + 1) / 2 * SIZE)


def _text_pixels(image: np.ndarray) -> int:
    """Light grey-to-white pixels in the top left quarter: the HUD's text (the egg is never
    white there: its top is lit by one light at a time)."""
    corner = image[: SIZE // 4, : SIZE // 2]
    return int(((corner.min(axis=2) > 150) & (np.ptp(corner, axis=2) < 40)).sum())


def _error_mask(image: np.ndarray) -> np.ndarray:
    """Where the error text's red (255, 110, 110) is: red well above green, green = blue
    (the lit egg's yellow has green = red, its blue has red = green)."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return (r > 150) & (g < 0.75 * r) & (np.abs(g - b) < 30)


def _error_pixels(image: np.ndarray) -> int:
    return int(_error_mask(image).sum())


def _error_top(image: np.ndarray) -> int:
    """The first row with error text in it."""
    rows = np.nonzero(_error_mask(image).any(axis=1))[0]
    return int(rows[0]) if rows.size else SIZE


# The message's dark box reaches above the first row of red text by the app's margin (8 px)
# plus the gap between the line's top and its tallest glyph's top (a few px), and at most a
# whole line (the 10 pt font's line is 13-16 px, by font build and DPI).
BOX_ABOVE_TEXT = 8 + 16


def _first_changed_row(image: np.ndarray, before: np.ndarray) -> int:
    """The first row where `image` differs from `before` (the height when none does)."""
    rows = np.nonzero((image != before).any(axis=(1, 2)))[0]
    return int(rows[0]) if rows.size else SIZE


def _changes(image: np.ndarray, before: np.ndarray) -> str:
    """Where and how much `image` differs from `before`, for a failure's message."""
    changed = (image != before).any(axis=2)
    rows, cols = np.nonzero(changed)
    if not rows.size:
        return "no change"
    return (
        f"{changed.sum()} pixels changed in rows {rows.min()}-{rows.max()}, columns "
        f"{cols.min()}-{cols.max()}, by up to {np.abs(image - before).max()}; "
        f"error text from row {_error_top(image)}"
    )


def _highlight(channel: np.ndarray) -> np.ndarray:
    """(row, column) centroid of the brightest part (the top 5 % of the lit range) of one
    channel: that light's highlight."""
    peak = channel.max()
    assert peak > AMBIENT + 60, "the light lights nothing in view"
    rows, cols = np.nonzero(channel >= peak - 0.05 * (peak - AMBIENT))
    return np.array([rows.mean(), cols.mean()])


BLUE, RED, GREEN = 2, 0, 1


def test_left_drag_moves_the_blue_light_only(app: App):
    before = app.grab()
    app.drag(1, 120, 0)  # 120 px at 0.5 deg/px: azimuth 45 -> -15 degrees
    after = app.wait_for(lambda image: not np.array_equal(image, before), "the drag")
    moved = _highlight(after[..., BLUE]) - _highlight(before[..., BLUE])
    # The light is in front of the egg and follows the mouse: to the right, round the egg's
    # right side, and its highlight follows.
    assert moved[1] > 15, f"blue highlight moved by {moved} px (row, column)"
    assert np.array_equal(after[..., RED], before[..., RED]), "the yellow light moved"

    app.key("r")
    app.wait_for(lambda image: np.array_equal(image, before), "the reset scene")


def test_right_drag_moves_the_yellow_light_only(app: App):
    before = app.grab()
    app.drag(3, -120, 0)  # azimuth 200 -> 140 degrees: from behind the egg to its front left
    after = app.wait_for(lambda image: not np.array_equal(image, before), "the drag")
    moved = _highlight(after[..., RED]) - _highlight(before[..., RED])
    assert np.hypot(*moved) > 5, f"yellow highlight moved by {moved} px"
    lit_before = (before[..., RED] > AMBIENT + 20).sum()
    lit_after = (after[..., RED] > AMBIENT + 20).sum()
    assert lit_after > 1.5 * lit_before, "the yellow light did not come round to the front"
    assert np.array_equal(after[..., BLUE], before[..., BLUE]), "the blue light moved"


def test_vertical_drag_raises_the_light(app: App):
    before = app.grab()
    app.drag(1, 0, -60)  # the pointer up 60 px (X's y grows downward): elevation 20 -> 50
    after = app.wait_for(lambda image: not np.array_equal(image, before), "the drag")
    moved = _highlight(after[..., BLUE]) - _highlight(before[..., BLUE])
    assert moved[0] < -5, f"blue highlight moved by {moved} px (row, column)"


def test_middle_drag_orbits_the_camera_and_scroll_zooms(app: App):
    before = app.grab()
    app.drag(2, 80, 0)
    turned = app.wait_for(lambda image: not np.array_equal(image, before), "the camera orbit")
    assert not np.array_equal(turned[..., RED], before[..., RED])
    assert not np.array_equal(turned[..., BLUE], before[..., BLUE])
    egg = (turned.max(axis=2) > 20).sum()
    app.xdotool("click", "--repeat", 3, "--delay", 30, 4)  # wheel up: towards the target
    nearer = app.wait_for(lambda image: (image.max(axis=2) > 20).sum() > 1.3 * egg, "a zoom")
    assert (nearer.max(axis=2) > 20).sum() < SIZE * SIZE


def _marker_centre(image: np.ndarray, light: str) -> np.ndarray:
    """(row, column) centroid of the flat marker colour of `light`: pure blue (0, 0, 255) or
    pure yellow (255, 255, 0); the lit egg always has the other light's ambient 51 in them."""
    r, g, b = (image[..., i] for i in range(3))
    if light == "blue":
        mask = (b > 200) & (r < 20) & (g < 20)
    else:
        mask = (r > 200) & (g > 200) & (b < 20)
    rows, cols = np.nonzero(mask)
    assert rows.size > 5, f"no {light} marker on screen"
    return np.array([rows.mean(), cols.mean()])


@pytest.mark.parametrize(
    ("light", "button", "where"),
    [("blue", 1, "lights.blue.orbit.azimuth=60"),  # in front of the egg, to its right
     ("yellow", 3, "lights.yellow.orbit.azimuth=215"),  # behind it, to its left
     ("yellow", 3, "lights.yellow.orbit.azimuth=330")],  # behind it, to its right
    ids=["front", "behind-left", "behind-right"],
)  # fmt: skip
@pytest.mark.parametrize(("dx", "dy"), [(40, 0), (-40, 0), (0, -30)], ids=["right", "left", "up"])
def test_a_marker_follows_the_drag_in_front_and_behind(
    start_app: Callable[..., App], light: str, button: int, where: str, dx: int, dy: int
):
    app = start_app(where)
    app.key("l")  # markers on, HUD off
    before = app.wait_for(lambda image: _marker_pixels(image, light) > 5, "the marker")
    start = _marker_centre(before, light)
    app.drag(button, dx, dy, steps=4)
    after = app.wait_for(lambda image: not np.array_equal(image, before), "the drag")
    moved = _marker_centre(after, light) - start  # (rows down, columns right)
    assert np.sign(moved[1]) == np.sign(dx) or dx == 0, f"{light} marker moved by {moved}"
    assert abs(moved[1]) > 5 or dx == 0, f"{light} marker moved by {moved}"
    if dy:  # X's y grows downward: the pointer up (dy < 0), the marker up
        assert moved[0] < -5, f"{light} marker moved by {moved}"


def _marker_pixels(image: np.ndarray, light: str) -> int:
    r, g, b = (image[..., i] for i in range(3))
    if light == "blue":
        return int(((b > 200) & (r < 20) & (g < 20)).sum())
    return int(((r > 200) & (g > 200) & (b < 20)).sum())


def test_forty_wheel_clicks_stop_outside_the_egg(app: App):
    """The zoom stops outside the scene's sphere plus the near plane: the egg is whole on a
    background that still shows round it, not a grey inside."""
    app.xdotool("click", "--repeat", 40, "--delay", 20, 4)  # wheel up: towards the target
    time.sleep(1.0)
    image = app.wait_for(lambda image: True, "a steady picture")
    background = image.max(axis=2) == 0
    assert background.sum() > 0.1 * SIZE * SIZE, f"{background.sum()} background pixels"
    for corner in (image[0, 0], image[0, -1], image[-1, 0], image[-1, -1]):
        assert corner.max() == 0, "a corner is not the background"
    # The egg nearer than at the start: the wheel did zoom.
    assert (image.max(axis=2) > 20).sum() > 2000


def test_editing_the_colour_shows_within_a_second(app: App, scene_copy: Path):
    """...and the blue light, dragged before the edit, stays where the drag left it."""
    start_picture = app.grab()
    app.drag(1, 60, 0)
    before = app.wait_for(lambda image: not np.array_equal(image, start_picture), "the drag")
    yellow_lit = before[..., RED] > AMBIENT + 60
    assert yellow_lit.sum() > 100 and (before[..., GREEN][yellow_lit] > AMBIENT + 40).all()
    text = scene_copy.read_text()
    assert text.count("color: [1, 1, 0]") == 1
    scene_copy.write_text(text.replace("color: [1, 1, 0]", "color: [1, 0, 0]"))
    # The app polls every 0.25 s and redraws at once: about half a second at most, plus
    # this test's own grabs (two equal ones in a row) on a busy machine.
    after = app.wait_for(
        lambda image: (image[..., GREEN][yellow_lit] <= AMBIENT + 3).all(), "red", timeout=1
    )
    assert np.array_equal(after[..., RED], before[..., RED]), "red is as yellow's red was"
    assert np.array_equal(after[..., BLUE], before[..., BLUE]), "the blue light was put back"
    assert "reloaded" in app.stdout()


def test_a_broken_file_keeps_the_last_good_scene_until_fixed(app: App, scene_copy: Path):
    good = scene_copy.read_text()
    before = app.wait_for(lambda image: True, "a steady picture")
    broken = good.replace("    color: [1, 1, 0]", "    colr: [1, 1, 0]")
    line = broken.splitlines().index("    colr: [1, 1, 0]") + 1
    scene_copy.write_text(broken)
    shown = app.wait_for(lambda image: _error_pixels(image) > 50, "the error", timeout=3)
    assert app.process.poll() is None
    assert f"{scene_copy}:{line}:5: lights[1].colr: unknown key" in app.stderr()
    # Only the message's box changed: the scene above it is the last good one, egg included.
    first = _first_changed_row(shown, before)
    egg_bottom = np.nonzero(before.max(axis=(1, 2)) > 0)[0][-1]
    assert first >= _error_top(shown) - BOX_ABOVE_TEXT, _changes(shown, before)
    assert first > egg_bottom, (first, egg_bottom)

    scene_copy.write_text("lights: [\n  {name: a\n")  # not even YAML
    time.sleep(1.0)
    assert app.process.poll() is None
    assert re.search(rf"{re.escape(str(scene_copy))}:\d+:\d+: ", app.stderr().split("colr")[-1])
    # This message has its own length, so its backing has its own top; with a long tmp
    # path it wraps to more lines and may cover the egg's bottom, but not most of the egg.
    shown = app.grab()
    first = _first_changed_row(shown, before)
    assert first >= _error_top(shown) - BOX_ABOVE_TEXT, _changes(shown, before)
    egg = before.max(axis=2) > 0
    assert egg[:first].sum() > 0.8 * egg.sum()

    scene_copy.write_text(good)
    app.wait_for(lambda image: np.array_equal(image, before), "the error cleared", timeout=3)


def test_an_app_that_fails_to_start_is_stopped_and_its_logs_closed(
    xdisplay: str, scene_copy: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
):
    """A failed App() leaves no app running (with a window titled like the next test's) and
    none of its logs open."""
    started: list[subprocess.Popen] = []
    popen = subprocess.Popen

    def recording(*args: object, **kwargs: object) -> subprocess.Popen:
        started.append(process := popen(*args, **kwargs))
        return process

    def no_window(*args: object, **kwargs: object) -> str:
        raise xscreen.XScreenError("no window titled 'two lights' within 30 s")

    monkeypatch.setattr(subprocess, "Popen", recording)
    monkeypatch.setattr(xscreen, "find_window", no_window)
    descriptors = len(os.listdir("/proc/self/fd"))
    with pytest.raises(pytest.fail.Exception, match="no window titled"):
        App(xdisplay, scene_copy, tmp_path)
    (process,) = started
    assert process.poll() is not None, "the app is still running"
    assert len(os.listdir("/proc/self/fd")) == descriptors, "a log is still open"


def test_a_new_window_size_in_the_file_resizes_the_window(
    xdisplay: str, scene_copy: Path, tmp_path: Path
):
    """The window takes the reloaded file's size and draws the egg at it, centred."""
    text = scene_copy.read_text()
    assert text.count("size: [800, 800]") == 1
    scene_copy.write_text(text.replace("size: [800, 800]", f"size: [{SIZE}, {SIZE}]"))
    app = App(xdisplay, scene_copy, tmp_path, set_size=False)
    try:
        app.hide_hud_and_markers()
        before = np.nonzero(app.grab().max(axis=2) > AMBIENT - 5)[0]
        scene_copy.write_text(text.replace("size: [800, 800]", "size: [300, 200]"))
        deadline = time.monotonic() + 30  # a hang guard only
        while app.geometry()[2:] != (300, 200):
            assert time.monotonic() < deadline, f"still {app.geometry()[2:]}; {app.stderr()}"
            time.sleep(0.05)
        app.x, app.y = app.geometry()[:2]
        image = xscreen.wait_for_grab(
            lambda: app.grab((300, 200)),
            lambda image: (image.max(axis=2) > AMBIENT - 5).sum() > 1000,
            timeout=5,
            alive=app.alive,
        )
        assert image is not None, f"no egg drawn at the new size; stderr:\n{app.stderr()}"
        rows, cols = np.nonzero(image.max(axis=2) > AMBIENT - 5)
        # fov_y is vertical: the egg keeps its share of the window's height, and it sits in
        # the middle of the new width. So the viewport and the projection followed the size.
        share = (before.max() - before.min()) / SIZE
        assert (rows.max() - rows.min()) / 200 == pytest.approx(share, abs=3 / 200)
        # The egg is symmetric about its vertical axis: its columns are centred on the
        # window's (149.5), but for a pixel on one side from rasterisation.
        assert abs((cols.min() + cols.max()) / 2 - 149.5) <= 0.5, (cols.min(), cols.max())
        assert app.process.poll() is None
    finally:
        app.close()


def test_s_saves_the_window_as_a_png_beside_the_scene(app: App, scene_copy: Path):
    from PIL import Image

    before = app.grab()
    app.key("s")
    deadline = time.monotonic() + 30  # a hang guard only
    while not (saved := sorted(scene_copy.parent.glob("two_lights-*.png"))):
        assert time.monotonic() < deadline, f"no screenshot; stderr:\n{app.stderr()}"
        time.sleep(0.05)
    time.sleep(0.2)  # let the writer finish
    image = np.asarray(Image.open(saved[0]).convert("RGB")).astype(int)
    assert image.shape == (SIZE, SIZE, 3)
    assert np.abs(image - before).max() <= 1, "the PNG is what the screen shows"


def test_s_says_where_the_screenshot_went(app: App, scene_copy: Path):
    before = app.grab()
    app.key("s")
    bottom = slice(SIZE - 60, SIZE)

    def white_text(image: np.ndarray) -> int:
        part = image[bottom]
        return int((part.min(axis=2) > 200).sum())

    app.wait_for(lambda image: white_text(image) > 100 > white_text(before), "the message",
                 settled=False)  # fmt: skip
    (saved,) = scene_copy.parent.glob("two_lights-*.png")
    assert f"screenshot saved: {saved}" in app.stdout()


def test_a_small_window_opens_with_the_compact_hud_and_h_cycles(
    xdisplay: str, scene_copy: Path, tmp_path: Path
):
    """At 400 x 400: the compact HUD (title and frame time: two lines), H: off, H: full (many
    lines), H: compact again."""
    app = App(xdisplay, scene_copy, tmp_path)
    try:

        def rows(image: np.ndarray) -> int:  # rows with HUD text in the left half
            left = image[:, : SIZE // 2]
            return int(((left.min(axis=2) > 150) & (np.ptp(left, axis=2) < 40)).any(axis=1).sum())

        compact = app.wait_for(lambda image: rows(image) > 0, "the compact HUD")
        app.key("h")
        app.wait_for(lambda image: rows(image) == 0, "the HUD off")
        app.key("h")
        full = app.wait_for(lambda image: rows(image) > 2 * rows(compact), "the full HUD",
                            settled=False)  # fmt: skip
        # The full HUD lists the keys; the compact one is about two lines of text.
        assert rows(compact) < 40 < rows(full), (rows(compact), rows(full))
        app.key("h")
        app.wait_for(lambda image: 0 < rows(image) < 40, "the compact HUD again", settled=False)
    finally:
        app.close()


def _marker_box(image: np.ndarray, point: tuple[int, int], light: str, half: int = 14) -> int:
    """The marker-coloured pixels of `light` within `half` px of `point`."""
    (row, col) = point
    return _marker_pixels(image[row - half : row + half, col - half : col + half], light)


def test_a_marker_under_the_hud_is_not_dimmed(start_app: Callable[..., App], scene_copy: Path):
    # The blue light up and to the left: under the full HUD's box at 400 x 400.
    app = start_app("lights.blue.orbit.azimuth=120", "lights.blue.orbit.elevation=40")
    scene = load_scene(scene_copy, ["lights.blue.orbit.azimuth=120",
                                    "lights.blue.orbit.elevation=40"])  # fmt: skip
    (light,) = (x for x in scene.lights if x.name == "blue")
    clip = scene.camera.projection_matrix(1.0) @ scene.camera.view_matrix() @ [
        *light.world_position(), 1]  # fmt: skip
    x, y = clip[:2] / clip[3]
    point = int((1 - y) / 2 * SIZE), int((x + 1) / 2 * SIZE)
    app.key("l")
    bare = app.wait_for(lambda image: _marker_box(image, point, "blue") > 20, "the marker")
    app.key("h")  # off -> full
    under = app.wait_for(lambda image: _text_pixels(image) > 200, "the full HUD")
    box = (slice(point[0] - 14, point[0] + 14), slice(point[1] - 14, point[1] + 14))
    marker = _marker_mask(bare[box], "blue")
    # The HUD has no band: only its letters (and their outline) cover the marker, which
    # keeps its colour everywhere else (a band would have dimmed all of it).
    same = (under[box][marker] == bare[box][marker]).all(axis=1)
    assert same.mean() > 0.5, f"the marker was dimmed: {same.mean():.2f} of it as it was"
    assert not same.all(), "the HUD's text is over the marker"


def _marker_mask(image: np.ndarray, light: str) -> np.ndarray:
    r, g, b = (image[..., i] for i in range(3))
    if light == "blue":
        return (b > 200) & (r < 20) & (g < 20)
    return (r > 200) & (g > 200) & (b < 20)


def test_a_marker_behind_the_egg_is_an_outline(start_app: Callable[..., App], scene_copy: Path):
    """The yellow light straight behind the egg's middle: its marker is drawn, as edges only
    (fewer pixels than the same marker seen whole with the egg moved out of the way)."""
    behind = ["lights.yellow.orbit.azimuth=270", "lights.yellow.orbit.elevation=-25"]
    scene = load_scene(scene_copy, behind)
    (light,) = (x for x in scene.lights if x.name == "yellow")
    clip = scene.camera.projection_matrix(1.0) @ scene.camera.view_matrix() @ [
        *light.world_position(), 1]  # fmt: skip
    x, y = clip[:2] / clip[3]
    point = int((1 - y) / 2 * SIZE), int((x + 1) / 2 * SIZE)
    hidden = start_app(*behind)
    hidden.key("l")
    outline = hidden.wait_for(lambda image: _marker_box(image, point, "yellow") > 3, "the outline")
    hidden.close()
    clear = start_app(*behind, "objects.egg.position=[9, -5, 0]")
    clear.key("l")
    whole = clear.wait_for(lambda image: _marker_box(image, point, "yellow") > 20, "the marker")
    seen, full = _marker_box(outline, point, "yellow"), _marker_box(whole, point, "yellow")
    assert 3 < seen < 0.7 * full, (seen, full)
    # Its middle is the egg, not the marker: an outline, not a filled (or dimmed) shape.
    egg = outline[point[0] - 2 : point[0] + 3, point[1] - 2 : point[1] + 3]
    assert (egg.max(axis=2) > 40).mean() > 0.5


def test_hud_and_markers_come_back(app: App, scene_copy: Path):
    app.key("h")
    app.key("l")
    row, col = _screen_point(scene_copy, "yellow")
    around = (slice(row - 3, row + 4), slice(col - 3, col + 4))  # a letter may cover one pixel

    def yellow(image: np.ndarray) -> bool:
        r, g, b = (image[around][..., k] for k in range(3))
        return bool(((r > 200) & (g > 200) & (b < 60)).any())

    image = app.wait_for(lambda image: _text_pixels(image) > 200 and yellow(image),
                         "HUD and markers")  # fmt: skip
    assert yellow(image), "the yellow light's marker is yellow"


def test_wireframe_points_filled_and_normals(start_app: Callable[..., App]):
    app = start_app("objects.egg.resolution=8")  # coarse: its wireframe has holes to see
    filled = app.grab()

    def lit(image: np.ndarray) -> int:
        return int((image.max(axis=2) > 20).sum())

    app.key("w")
    wire = app.wait_for(lambda image: lit(image) < 0.9 * lit(filled), "the wireframe")
    app.key("p")
    points = app.wait_for(lambda image: lit(image) < 0.8 * lit(wire), "the points")
    assert lit(points) > 20  # a pixel per vertex seen: 8 x 8 of them, half in front
    app.key("f")
    app.wait_for(lambda image: np.array_equal(image, filled), "the filled egg")
    app.key("n")
    outside = filled.max(axis=2) <= 20  # the normals stick out of the silhouette

    def sticking_out(image: np.ndarray) -> int:
        return int((image.max(axis=2)[outside] > 20).sum())

    app.wait_for(lambda image: sticking_out(image) > 20, "the normals")
    app.key("n")
    app.wait_for(lambda image: np.array_equal(image, filled), "the normals gone")


def test_g_three_times_is_the_same_picture_and_m_toggles_the_model(app: App):
    phong = app.grab()
    shadings = [phong]
    for _ in range(3):
        app.key("g")
        shadings.append(
            app.wait_for(lambda image: not np.array_equal(image, shadings[-1]), "a new shading")
        )
    gouraud, flat, again = shadings[1:]
    assert not np.array_equal(gouraud, flat)
    assert np.array_equal(again, phong), "phong -> gouraud -> flat -> phong"
    app.key("m")
    blinn = app.wait_for(lambda image: not np.array_equal(image, phong), "blinn's highlight")
    # Blinn's (N.H)^n with the same n is a wider highlight: more of the egg near the peak.
    assert (blinn[..., BLUE] > 200).sum() > (phong[..., BLUE] > 200).sum()
    app.key("m")
    app.wait_for(lambda image: np.array_equal(image, phong), "phong again")


def test_plus_and_minus_change_the_resolution_live(start_app: Callable[..., App]):
    app = start_app("objects.egg.resolution=8")
    app.key("w")

    def lit(image: np.ndarray) -> int:
        return int((image.max(axis=2) > 20).sum())

    coarse = app.wait_for(lambda image: lit(image) < 30000, "the wireframe")
    app.key("plus")
    finer = app.wait_for(lambda image: lit(image) > 1.5 * lit(coarse), "a finer wireframe")
    app.key("minus")
    app.wait_for(lambda image: np.array_equal(image, coarse), "the coarse wireframe again")
    app.key("minus")  # 8 -> 4, the egg's lowest
    app.key("minus")  # and no further
    lowest = app.wait_for(lambda image: lit(image) < lit(coarse), "the coarsest")
    # The keypad's + (after Shift-plus, xdotool's next "plus" reached pyglet as a bare Shift)
    app.key("KP_Add")
    app.wait_for(lambda image: np.array_equal(image, coarse), "one press back up")
    assert lit(finer) > lit(coarse) > lit(lowest)


def test_ctrl_s_writes_the_dragged_azimuth_and_keeps_the_comments(app: App, scene_copy: Path):
    text = scene_copy.read_text()
    start = app.grab()
    app.drag(1, 60, 0)  # in front: azimuth 45 -> 15
    dragged = app.wait_for(lambda image: not np.array_equal(image, start), "the drag")
    app.key("ctrl+s")
    deadline = time.monotonic() + 30  # a hang guard only
    while "reloaded" not in app.stdout():
        assert time.monotonic() < deadline, f"no reload; stdout:\n{app.stdout()}{app.stderr()}"
        time.sleep(0.05)
    after = scene_copy.read_text()
    assert "orbit: {radius: 10, azimuth: 15, elevation: 20}" in after
    comments = [line for line in text.splitlines() if line.lstrip().startswith("#")]
    assert comments == [line for line in after.splitlines() if line.lstrip().startswith("#")]
    assert len(after.splitlines()) == len(text.splitlines())
    # Once the save's message (4 s) has gone, the picture is the dragged one pixel for pixel.
    app.wait_for(lambda image: np.array_equal(image, dragged), "the dragged picture", timeout=8)
    check = subprocess.run([sys.executable, "-m", "eggscene", "check", str(scene_copy)],
                           cwd=ROOT, capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 0, check.stdout + check.stderr


def test_ctrl_s_does_not_overwrite_a_file_changed_on_disk(app: App, scene_copy: Path):
    app.drag(1, 60, 0)
    time.sleep(0.3)
    # Changed behind the app's back without its reload seeing it yet is hard to time; a
    # change it has not loaded: a broken file (the app keeps the last good scene).
    broken = scene_copy.read_text().replace("    color: [1, 1, 0]", "    colr: [1, 1, 0]")
    scene_copy.write_text(broken)
    app.wait_for(lambda image: _error_pixels(image) > 50, "the error", timeout=3)
    app.key("ctrl+s")
    deadline = time.monotonic() + 30  # a hang guard only
    while "changed on disk" not in app.stdout():
        assert time.monotonic() < deadline, f"stdout:\n{app.stdout()}"
        time.sleep(0.05)
    assert scene_copy.read_text() == broken
    assert "--set lights.blue.orbit.azimuth=15" in app.stdout()


def test_shift_middle_pans_and_home_goes_back(app: App):
    start = app.grab()

    def egg_columns(image: np.ndarray) -> float:
        cols = np.nonzero((image.max(axis=2) > AMBIENT - 5).any(axis=0))[0]
        return (cols.min() + cols.max()) / 2

    app.xdotool("keydown", "shift")
    app.drag(2, 60, 0, steps=6)
    app.xdotool("keyup", "shift")
    panned = app.wait_for(lambda image: not np.array_equal(image, start), "the pan")
    # The egg follows the mouse right by about the drag (it is near the target's depth).
    assert 30 < egg_columns(panned) - egg_columns(start) < 90
    app.key("Home")
    app.wait_for(lambda image: np.array_equal(image, start), "the file's view")


def test_space_pauses_and_resumes_the_spin(xdisplay: str, scene_copy: Path, tmp_path: Path):
    spinning = App(xdisplay, scene_copy, tmp_path, "objects.egg.spin={axis: [0, 0, 1], speed: 90}")
    try:
        spinning.key("h")  # the HUD's frame time changes every frame too
        time.sleep(0.3)
        first = spinning.grab()
        spinning.wait_for(lambda image: not np.array_equal(image, first), "a spin", settled=False)
        spinning.key("space")
        paused = spinning.wait_for(lambda image: True, "the spin paused")
        time.sleep(0.5)
        assert np.array_equal(spinning.grab(), paused)
        spinning.key("space")
        spinning.wait_for(
            lambda image: not np.array_equal(image, paused), "the spin again", settled=False
        )
    finally:
        spinning.close()


def test_escape_quits(app: App):
    app.key("Escape")
    assert app.process.wait(10) == 0


@pytest.mark.parametrize("display", [None, ":4093"], ids=["unset", "no-server"])
def test_no_display_is_one_line_and_status_2(display: str | None):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    if display is not None:
        assert not Path(f"/tmp/.X11-unix/X{display[1:]}").exists()
        env["DISPLAY"] = display
    result = subprocess.run(
        [sys.executable, "-m", "eggscene", "run", str(SCENE)],
        env=env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "no display" in lines[0]
    assert "eggscene render" in lines[0] and "xvfb-run" in lines[0]


@pytest.mark.parametrize(
    "override",
    [{"MESA_GLSL_VERSION_OVERRIDE": "120"},
     {"MESA_GLSL_VERSION_OVERRIDE": "120", "MESA_GL_VERSION_OVERRIDE": "2.1"}],
    ids=["glsl-1.20", "gl-2.1"],
)  # fmt: skip
def test_a_driver_too_old_is_one_line_and_a_failure(xdisplay: str, override: dict[str, str]):
    """Mesa told to offer only GLSL 1.20 (and GL 2.1): on Xvfb's llvmpipe no 3.3 context can be
    made (a driver that made one would refuse the shaders instead); either way one line."""
    env = {**xscreen.display_env(xdisplay), **override}
    env.pop("EGGSCENE_TRACEBACK", None)
    result = subprocess.run(
        [sys.executable, "-m", "eggscene", "run", str(SCENE)],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert result.returncode != 0
    assert "Traceback" not in result.stderr, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("eggscene run: "), result.stderr


def test_a_ctrl_click_on_the_egg_shows_the_panel_with_explains_numbers(app: App):
    """A real Ctrl+click picks the egg; the window says the point that `explain`
    gives for that pixel, and the panel's text appears at the bottom right."""
    from eggscene.cpu.explain import explain, vector

    scene = load_scene(app.scene, [f"window.size=[{SIZE},{SIZE}]"])
    (e,) = explain(scene, [(SIZE // 2, SIZE * 3 // 8)], (SIZE, SIZE))
    before = app.grab()
    app.xdotool("mousemove", "--window", app.window, SIZE // 2, SIZE * 3 // 8,
                "keydown", "ctrl", "click", 1, "keyup", "ctrl")  # fmt: skip
    deadline = time.monotonic() + 30  # a hang guard only
    while "picked egg" not in app.stdout():
        assert time.monotonic() < deadline, f"no pick; stderr:\n{app.stderr()}"
        time.sleep(0.05)
    assert f"picked egg at pixel {SIZE // 2},{SIZE * 3 // 8}" in app.stdout()
    assert f"P = {vector(e.sample.point)}" in app.stdout()

    def panel_text(image: np.ndarray) -> int:
        corner = image[SIZE // 2 :, SIZE // 4 :]
        return int((corner.min(axis=2) > 180).sum())

    app.wait_for(lambda image: panel_text(image) > panel_text(before) + 200, "the panel")


def _wait_for_panels(app: App, count: int, timeout: float = 10) -> list[tuple[str, list[str]]]:
    """The first `count` panel blocks the window printed (header, lines), waiting for them."""
    deadline = time.monotonic() + timeout
    while True:
        lines = app.stdout().splitlines()
        starts = [i for i, line in enumerate(lines) if line.startswith("panel: ")]
        blocks = [(lines[i], lines[i + 1 : lines.index("end of panel", i)])
                  for i in starts if "end of panel" in lines[i:]]  # fmt: skip
        if len(blocks) >= count:
            return blocks
        assert time.monotonic() < deadline, (
            f"{len(blocks)} of {count} panels printed; stderr:\n{app.stderr()}"
        )
        app.alive()
        time.sleep(0.05)


def _numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)])


def test_dragging_a_light_changes_the_panels_diffuse_term_as_the_formula_says(app: App):
    """Ctrl+click on the egg, then drag the blue light (the left button): the panel
    printed at the drag's end gives the blue light's diffuse term that the CPU reference
    (`eggscene explain`'s) gives for that pixel with the orbit angles the window printed."""
    from eggscene.cpu.explain import explain, vector

    pixel = (SIZE // 2, SIZE * 3 // 8)
    app.xdotool("mousemove", "--window", app.window, *pixel,
                "keydown", "ctrl", "click", 1, "keyup", "ctrl")  # fmt: skip
    _wait_for_panels(app, 1)
    app.drag(1, 48, 0)
    (first, after) = _wait_for_panels(app, 2)[:2]

    def diffuse(block: tuple[str, list[str]], light: str) -> str:
        lines = block[1]
        start = next(i for i, line in enumerate(lines) if line.startswith(f"{light} ("))
        line = lines[start + 2]
        assert "diffuse = " in line, lines
        return line.split("diffuse = ")[1]

    def formula(header: str) -> str:
        az, el = re.search(r"blue azimuth (\S+) elevation (\S+),", header).groups()
        scene = load_scene(app.scene, [f"window.size=[{SIZE},{SIZE}]",
                                       f"lights[0].orbit.azimuth={az}",
                                       f"lights[0].orbit.elevation={el}"])  # fmt: skip
        (e,) = explain(scene, [pixel], (SIZE, SIZE))
        (blue,) = [part for part in e.sample.lights if part.light.name == "blue"]
        return vector(blue.diffuse)

    assert first[0] != after[0], "the drag moved the blue light"
    assert diffuse(first, "blue") != diffuse(after, "blue"), "its diffuse term changed"
    assert diffuse(first, "yellow") == diffuse(after, "yellow"), "the yellow one's did not"
    for block in (first, after):
        np.testing.assert_allclose(_numbers(diffuse(block, "blue")),
                                   _numbers(formula(block[0])), rtol=2e-3, atol=1e-4)  # fmt: skip
