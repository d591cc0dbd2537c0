"""The window's live reload of the student's function (`lighting.function`), on Xvfb: the
.glsl file is watched beside the scene; a broken one keeps the last good program drawing (a
drag still moves the light on screen) and shows its compile error located in the student's
file; the fixed file's program takes effect; a macro bomb is refused by the reload thread's
compiling worker while the frames keep coming. The window, its fixtures and the picture
helpers are test_app_xvfb's."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np

from tests.screen import test_app_xvfb as screen
from tests.screen.test_app_xvfb import (
    AMBIENT,
    BLUE,
    BOX_ABOVE_TEXT,
    SIZE,
    App,
    _changes,
    _error_pixels,
    _error_top,
    _first_changed_row,
)

xdisplay, scene_copy, start_app = screen.xdisplay, screen.scene_copy, screen.start_app

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "tests" / "data" / "light_term" / "correct" / "reference.glsl"
HEAD = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n"
BROKEN = HEAD + "    float x = 1.0;\n    return m.kd * dot(N, L) + x;\n}\n"  # L: line 4
# each of the two lights: the egg all one green (not red: the error text's colour)
GREEN = HEAD + "    return vec3(0.0, 0.25, 0.0);\n}\n"
FAILED = "still showing the last good scene"


def _put(path: Path, text: str) -> None:
    """An editor's atomic save: a file beside, renamed over."""
    beside = path.with_name(path.name + ".saving")
    beside.write_text(text)
    os.replace(beside, path)


def test_a_broken_function_keeps_the_last_good_program_until_fixed(
    start_app: Callable[..., App], scene_copy: Path
):
    function = scene_copy.with_name("my_light.glsl")
    shutil.copy(REFERENCE, function)
    app = start_app("lighting.function=my_light.glsl")
    before = app.wait_for(lambda image: True, "a steady picture")
    assert app.stderr().count(FAILED) == 0, app.stderr()

    _put(function, BROKEN)
    shown = app.wait_for(lambda image: app.stderr().count(FAILED) == 1
                         and _error_pixels(image) > 50, "the compile error", timeout=10)
    app.alive()
    err = app.stderr()
    assert "my_light.glsl:4: " in err and "`L' undeclared" in err, err
    assert "Traceback" not in err
    # above the error's box the picture is the last good program's, pixel for pixel
    first = _first_changed_row(shown, before)
    assert first >= _error_top(shown) - BOX_ABOVE_TEXT, _changes(shown, before)
    egg = before.max(axis=2) > AMBIENT - 5
    assert egg[:first].sum() > 0.5 * egg.sum(), "the error's box covers most of the egg"

    # the frames keep coming, drawn by the last good program: a drag moves the blue light
    app.drag(1, 120, 0)
    dragged = app.wait_for(
        lambda image: not np.array_equal(image[:first, ..., BLUE], shown[:first, ..., BLUE]),
        "the drag moving the light above the error", timeout=10)
    assert np.array_equal(dragged[:first, ..., 0], shown[:first, ..., 0]), \
        "only the blue light moved: the program is still the good one"
    app.alive()

    reloads = app.stdout().count("reloaded")
    _put(function, GREEN)
    green = app.wait_for(lambda image: app.stdout().count("reloaded") > reloads
                         and _error_pixels(image) == 0 and image[SIZE // 2, SIZE // 2, 1] > 100,
                         "the fixed function's program", timeout=10)  # fmt: skip
    lit = green.max(axis=2) > 0
    assert lit.sum() > 0.8 * egg.sum()  # the egg, no box
    # 0.25 from each light, no ambient: 0.5 of 255 on every pixel of the egg but its edge
    levels = np.unique(green[lit][:, 1], return_counts=True)
    assert levels[0][np.argmax(levels[1])] in (127, 128), levels
    assert (green[lit][:, [0, 2]] == 0).all(), "no red or blue anywhere: the new program draws"
    assert app.stderr().count(FAILED) == 1
    app.alive()


# each level doubles the text: 2^27 copies of (x + x) from 800 bytes; compiled in this
# process it takes more than 12 GB (measured), in the reload thread's worker 3 GB at most
BOMB = "#define A0(x) (x + x)\n" + "".join(
    f"#define A{k}(x) A{k - 1}(A{k - 1}(x))\n" for k in range(1, 27)
) + HEAD + "    return m.kd * A26(1.0);\n}\n"


def test_a_function_that_would_take_all_the_memory_is_refused_by_the_worker(
    start_app: Callable[..., App], scene_copy: Path
):
    """The reload thread compiles a changed function in a worker with check's limits first:
    the window never compiles the macro bomb, keeps drawing, and says why it refused it."""
    function = scene_copy.with_name("my_light.glsl")
    shutil.copy(REFERENCE, function)
    app = start_app("lighting.function=my_light.glsl")
    before = app.wait_for(lambda image: True, "a steady picture")
    _put(function, BOMB)
    app.drag(1, 120, 0)  # while the worker compiles: the frames keep coming
    app.wait_for(lambda image: not np.array_equal(image[..., BLUE], before[..., BLUE]),
                 "the drag while the function is vetted", timeout=10, settled=False)
    app.wait_for(lambda image: app.stderr().count(FAILED) == 1 and _error_pixels(image) > 50,
                 "the refused function's message", timeout=60)  # fmt: skip
    app.alive()
    err = app.stderr()
    assert "lighting.function my_light.glsl: the compiling process failed" in err, err
    assert "or it needed more than 3 GB" in err
    # the last good program still draws, the blue light where the drag left it: above the
    # message's box the red channel (the yellow light's picture) is as it was
    shown = app.grab()
    box = _error_top(shown) - BOX_ABOVE_TEXT
    assert box > SIZE // 3, "the message covers most of the window"
    assert np.array_equal(shown[:box, ..., 0], before[:box, ..., 0])
    assert not np.array_equal(shown[:box, ..., BLUE], before[:box, ..., BLUE])
