"""The window on a lab screen, under Xvfb as tests/screen/test_app_xvfb.py runs it: text that
stays inside the window and off the picture, a window that fits its screen, the screenshot
keys, the normals key, a camera for every scene, and markers for lights out of the picture."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene.config.loader import load_scene
from tests.screen.test_app_xvfb import App, xdisplay  # noqa: F401  (the fixture)
from tools import xscreen

ROOT = Path(__file__).resolve().parents[2]


class LabApp(App):
    """`eggscene run` at any window size: the size the X server gives it is `self.size`."""

    def _start(self) -> None:
        title = load_scene(self.scene).title
        try:
            self.window = xscreen.find_window(self.display, title, alive=self.alive)
        except xscreen.XScreenError as error:
            pytest.fail(f"{error}; stderr:\n{self.stderr()}")
        self.x, self.y, *size = self.geometry()
        self.size = tuple(size)
        self.wait_for(lambda image: (image.max(axis=2) > 60).sum() > 2000, "a lit object",
                      settled=False)  # fmt: skip
        w, h = self.size
        self.xdotool("mousemove", "--window", self.window, w // 2, h // 2)
        self.xdotool("windowfocus", "--sync", self.window)

    def grab(self, size: tuple[int, int] | None = None) -> np.ndarray:
        return xscreen.grab(self.display, (self.x, self.y, *(size or self.size)))

    def steady(self) -> np.ndarray:
        return self.wait_for(lambda image: True, "a steady frame")


@pytest.fixture
def run_lab(xdisplay: str, tmp_path: Path) -> Iterator[Callable[..., LabApp]]:  # noqa: F811
    """run_lab(scene name, *overrides): the app on a copy of scenes/<name>.yaml."""
    started: list[LabApp] = []

    def start(name: str, *overrides: str) -> LabApp:
        copy = tmp_path / f"{name}.yaml"
        shutil.copy(ROOT / "scenes" / f"{name}.yaml", copy)
        app = LabApp(xdisplay, copy, tmp_path, *overrides, set_size=False)
        started.append(app)
        return app

    try:
        yield start
    finally:
        for app in started:
            app.close()


def _text(image: np.ndarray) -> np.ndarray:
    """Where the white text is (the HUD's, the panel's, the labels')."""
    return (image.min(axis=2) > 200) & (np.ptp(image, axis=2) < 30)


def test_at_500x400_the_panel_and_the_labels_stay_inside_the_window(run_lab):
    app = run_lab("two_lights", "window.size=[500, 400]")
    assert app.size == (500, 400)
    app.xdotool("mousemove", "--window", app.window, 250, 200, "keydown", "ctrl", "click", "1",
                "keyup", "ctrl")  # fmt: skip
    deadline = time.monotonic() + 30  # a hang guard only
    while "end of panel" not in app.stdout():
        assert time.monotonic() < deadline, f"no panel; stderr:\n{app.stderr()}"
        time.sleep(0.1)
    # the panel's frame, not any steady one: on a loaded machine two grabs before the frame
    # that draws it are equal too
    image = app.wait_for(lambda image: _text(image)[200:, 250:].sum() > 500,
                         "the panel, bottom right")  # fmt: skip
    text = _text(image)
    # Nothing is cut at the window's edges: text keeps a margin from each of them.
    assert not text[:, -4:].any() and not text[-4:, :].any() and not text[:4, :].any()
    # The HUD's two lines, then rows free of text before what follows: nothing covers them.
    empty = ~text.any(axis=1)
    first_gap = next(i for i in range(20, 100) if empty[i : i + 3].all())
    assert text[:first_gap].any(), "the HUD's text is there"


def test_the_hud_leaves_the_picture_its_colours(run_lab):
    """No band behind the HUD's text: away from its letters (and their outline), the picture
    under the HUD is the picture without it."""
    app = run_lab("two_lights", "window.size=[400, 400]",
                  "camera.fov_y=12")  # fmt: skip  (the egg fills the window, the HUD over it)
    with_hud = app.steady()
    app.key("h")  # compact -> off
    without = app.wait_for(lambda image: not _text(image)[:40, :250].any(), "the HUD off")
    region = (slice(0, 40), slice(0, 250))
    same = (with_hud[region] == without[region]).all(axis=2)
    lit = without[region].max(axis=2) > 30  # the egg, where a band would darken it
    assert lit.mean() > 0.5, "the egg is under the HUD"
    assert same[lit].mean() > 0.6, "only the letters and their outline change the picture"


def test_an_800x800_window_is_shrunk_to_fit_a_1024x768_screen(run_lab):
    app = run_lab("teapot")
    width, height = app.size
    assert width == height and height <= 0.9 * 768
    assert f"window 800x800 shrunk to {width}x{height} to fit the screen" in app.stdout()


def _saved(folder: Path, count: int, app: LabApp) -> list[Path]:
    deadline = time.monotonic() + 30  # a hang guard only
    while len(found := sorted(folder.glob("two_lights-*.png"))) < count:
        assert time.monotonic() < deadline, f"no screenshot; stderr:\n{app.stderr()}"
        time.sleep(0.05)
    time.sleep(0.3)  # the writer finishing
    return found


def test_s_saves_the_picture_alone_and_shift_s_with_the_hud(run_lab):
    app = run_lab("two_lights", "window.size=[400, 400]")
    app.steady()
    folder = app.scene.parent
    app.key("s")
    (bare,) = _saved(folder, 1, app)
    app.key("shift+s")
    with_hud = next(p for p in _saved(folder, 2, app) if p != bare)
    plain = np.asarray(Image.open(bare).convert("RGB"))
    shown = np.asarray(Image.open(with_hud).convert("RGB"))
    assert _text(shown)[:40, :250].sum() > 100, "Shift+S: the HUD's text"
    assert not _text(plain)[:40, :250].any(), "S: no HUD"
    # and no markers: the blue light's (pure blue) diamond is only on the Shift+S one
    blue = (shown[..., 2] > 200) & (shown[..., 0] < 40) & (shown[..., 1] < 40)
    assert blue.sum() > 20 and not ((plain[..., 2] > 200) & (plain[..., 0] < 40)
                                    & (plain[..., 1] < 40)).any()  # fmt: skip


def test_x_lights_the_scene_with_no_normals_and_back(run_lab, tmp_path):
    """X: Fig. 3's egg, as `eggscene render` draws it with normals: none; X again: Fig. 4's."""
    overrides = ("window.size=[400, 400]", "objects[0].spin.speed=0")
    app = run_lab("egg_yellow", *overrides)
    app.key("h")
    app.key("l")
    above = slice(0, 340)  # above the message that X says at the bottom
    smooth = app.wait_for(lambda image: not _text(image).any(), "the HUD off")[above]
    app.key("x")
    flat = app.wait_for(lambda image: np.abs(image[above] - smooth).max() > 30,
                        "normals: none")[above]  # fmt: skip
    app.key("x")
    back = app.wait_for(lambda image: np.abs(image[above] - flat).max() > 30,
                        "the scene's normals")[above]  # fmt: skip
    assert np.abs(back - smooth).max() <= 2
    out = tmp_path / "fig3.png"
    subprocess.run([sys.executable, "-m", "eggscene", "render", str(app.scene), "-o", str(out),
                    *(f"--set={o}" for o in (*overrides, "objects.egg.normals=none"))],
                   check=True, capture_output=True, timeout=120)  # fmt: skip
    expected = np.asarray(Image.open(out).convert("RGB")).astype(int)[above]
    egg = (smooth.max(axis=2) > 30) | (expected.max(axis=2) > 30)
    assert np.abs(flat - expected)[egg].mean() < 1.0, "the window draws what render draws"
    assert np.abs(smooth - expected)[egg].mean() > 10.0, "which is not the scene's own picture"


def test_a_scene_without_a_camera_binding_orbits_on_the_middle_button(run_lab):
    app = run_lab("teapot", "window.size=[400, 400]")
    before = app.steady()
    app.xdotool("mousemove", "--window", app.window, 200, 200, "mousedown", "2",
                "mousemove_relative", "--", "60", "0", "sleep", "0.1", "mouseup", "2")
    app.wait_for(lambda image: np.abs(image - before).max() > 40, "the camera moved")


def test_alt_left_moves_the_camera_when_every_button_drags_a_light(run_lab):
    app = run_lab("three_light_types", "window.size=[400, 400]")
    app.key("l")  # the markers would move with the camera too; the lights stay put
    before = app.steady()
    app.xdotool("mousemove", "--window", app.window, 200, 200, "keydown", "alt", "mousedown",
                "1", "mousemove_relative", "--", "80", "0", "sleep", "0.1", "mouseup", "1",
                "keyup", "alt")  # fmt: skip
    after = app.wait_for(lambda image: np.abs(image - before).max() > 40, "the camera moved")
    lit = before.max(axis=2) > 30
    # the egg turned under its fixed lights: its outline moved, it did not just relight
    assert (lit != (after.max(axis=2) > 30)).sum() > 200


def test_three_light_types_shows_its_three_markers(run_lab):
    """Each light is out of the picture: its marker is drawn at the edge on its side."""
    app = run_lab("three_light_types", "window.size=[400, 400]")
    app.key("h")
    markers = app.wait_for(lambda image: not _text(image).any(), "the HUD off")
    app.key("l")
    bare = app.wait_for(lambda image: np.abs(image - markers).max() > 40, "the markers off")
    changed = np.abs(markers - bare).max(axis=2) > 40
    r, g, b = (markers[..., k] for k in range(3))
    orange = changed & (r > 150) & (r > g + 40) & (g > b)
    blue = changed & (b > 100) & (b > r + 40) & (b > g)
    green = changed & (g > 120) & (g > r + 40) & (g > b + 40)
    assert orange.sum() > 20 and blue.sum() > 20 and green.sum() > 20, (
        orange.sum(), blue.sum(), green.sum())
