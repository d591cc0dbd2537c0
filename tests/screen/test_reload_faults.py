"""Live reload under file faults (issue 16), on Xvfb: one window, a dragged light, and the
scene file truncated, half written, deleted, made a directory, renamed over, swapped for a
FIFO and for a 2 GB sparse file, one after the other.

After each fault the app must be alive, show the error box and, above it, exactly the last
good picture with the blue light where the drag left it; a good file put back reloads with
the drag kept. The window, its fixtures and the picture helpers are test_app_xvfb's (see its
docstring for why the blue channel is the blue light's picture alone).
"""

from __future__ import annotations

import os
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from tests.screen import test_app_xvfb as screen
from tests.screen.test_app_xvfb import (
    AMBIENT,
    BLUE,
    BOX_ABOVE_TEXT,
    App,
    _changes,
    _error_pixels,
    _error_top,
    _first_changed_row,
    _highlight,
)

# test_app_xvfb's fixtures, found by pytest under these names: the same Xvfb per module,
# the same copy of the scene and the same App.
xdisplay, scene_copy, start_app = screen.xdisplay, screen.scene_copy, screen.start_app

FAILED = "still showing the last good scene"  # the app's stderr, once per failed reload


def _put(path: Path, data: bytes) -> None:
    """Write `data` to `path` as an editor's atomic save does: a file beside, renamed over."""
    beside = path.with_name(path.name + ".saving")
    beside.write_bytes(data)
    os.replace(beside, path)


def _remove(path: Path) -> None:
    """Whatever is at `path` now (a file, a FIFO, a directory) gone."""
    if path.is_dir() and not path.is_symlink():
        path.rmdir()
    elif path.exists() or path.is_symlink():
        path.unlink()


def _faults(good: bytes) -> list[tuple[str, Callable[[Path], None]]]:
    """(name, apply(path)): each leaves `path` a scene that cannot load, in a different way
    from the one before (so that the watcher sees a change and the error text is new)."""
    broken = good.replace(b"    color: [1, 1, 0]", b"    colr: [1, 1, 0]")
    assert broken != good

    def truncate(path: Path) -> None:
        with path.open("r+b") as file:  # in place, as an editor truncates before writing
            file.truncate(0)

    def half(path: Path) -> None:
        path.write_bytes(good[: len(good) // 2])

    def directory(path: Path) -> None:
        _remove(path)
        path.mkdir()

    def rename_over(path: Path) -> None:
        _remove(path)  # the directory: a file cannot be renamed over it
        _put(path, broken)

    def fifo(path: Path) -> None:
        _remove(path)
        os.mkfifo(path)

    def huge(path: Path) -> None:
        _remove(path)
        subprocess.run(["truncate", "-s", "2G", str(path)], check=True)  # sparse: no disk

    return [
        ("truncated to 0 bytes", truncate),
        ("half written", half),
        ("deleted", _remove),
        ("a directory", directory),
        ("a broken file renamed over it", rename_over),
        ("a FIFO", fifo),
        ("a 2 GB sparse file", huge),
    ]


def test_faults_keep_the_last_good_scene_and_the_dragged_light(
    start_app: Callable[..., App], scene_copy: Path
):
    app = start_app()
    good = scene_copy.read_bytes()
    start = app.grab()
    app.drag(1, 120, 0)  # the blue light 60 degrees round its orbit, following the mouse
    dragged = app.wait_for(lambda image: not np.array_equal(image, start), "the drag")
    highlight = _highlight(dragged[..., BLUE])
    # dragged right, the light (in front of the egg) and its highlight move right on screen
    assert (highlight - _highlight(start[..., BLUE]))[1] > 15, "the drag moved the blue light"
    egg = dragged.max(axis=2) > AMBIENT - 5

    previous = dragged
    for name, apply in _faults(good):
        failures = app.stderr().count(FAILED)
        apply(scene_copy)
        shown = app.wait_for(
            lambda image, failures=failures, previous=previous: (
                app.stderr().count(FAILED) > failures
                and _error_pixels(image) > 50
                and not np.array_equal(image, previous)
            ),  # this fault's message drawn
            f"the error for the file {name}",
            timeout=5,
        )
        app.alive()
        # Only the error's box changed: above it the picture is the last good one, pixel for
        # pixel, with the blue light's highlight (so the light) where the drag put it.
        first = _first_changed_row(shown, dragged)
        assert first >= _error_top(shown) - BOX_ABOVE_TEXT, f"{name}: {_changes(shown, dragged)}"
        assert highlight[0] < first, f"{name}: the error box covers the dragged highlight"
        assert egg[:first].sum() > 0.8 * egg.sum(), f"{name}: the box covers most of the egg"
        previous = shown

    _remove(scene_copy)
    reloads = app.stdout().count("reloaded")
    _put(scene_copy, good)
    app.wait_for(
        lambda image: app.stdout().count("reloaded") > reloads and np.array_equal(image, dragged),
        "the good file reloaded, the blue light still dragged",
        timeout=5,
    )
    app.alive()


COSTLY_OBJECT = """
  - name: torus
    shape: parametric
    x: "(3 + cos(2*pi*v)) * cos(2*pi*u)"
    y: "sin(2*pi*v)"
    z: "(3 + cos(2*pi*v)) * sin(2*pi*u)"
    resolution: 2048
    position: [30, 0, 0]
"""


def test_a_costly_surface_saved_over_the_scene_does_not_stop_the_frames(
    start_app: Callable[..., App], scene_copy: Path
):
    """Its mesh (4.2 M vertices, seconds to build) is built off the UI thread: meanwhile a
    drag still moves the light on screen, and the scene reloads when the mesh is ready."""
    app = start_app()
    good = scene_copy.read_text()
    start = app.grab()
    reloads = app.stdout().count("reloaded")
    marker = "\nlights:\n"
    assert good.count(marker) == 1
    _put(scene_copy, good.replace(marker, COSTLY_OBJECT + marker).encode())
    time.sleep(0.6)  # the reload thread has seen the change and is building
    app.drag(1, 120, 0)
    # the drag is drawn before the build ends: an order, not a time (the wait's 60 s only
    # guards against a hang; a UI thread busy building would draw it after the reload)
    app.wait_for(lambda image: not np.array_equal(image, start), "the drag while building",
                 timeout=60)  # fmt: skip
    assert app.stdout().count("reloaded") == reloads, \
        "the drag was drawn only once the mesh was built (or it was built too fast to tell)"
    app.wait_for(lambda image: app.stdout().count("reloaded") > reloads, "the reload",
                 timeout=90, settled=False)  # fmt: skip
    app.alive()


# 80 teapots of distinct sizes (each its own mesh) far off to the side: + takes them from
# resolution 16 to 32, 80 meshes of 32,768 vertices (seconds of numpy), within the budget
# of vertices; a second + (64: 10.5 M vertices) is over it.
TEAPOTS = "".join(f"  - {{shape: teapot, resolution: 16, size: {1 + k / 100}, "
                  f"position: [{60 + k}, 0, 0]}}\n" for k in range(80))  # fmt: skip


def test_plus_on_a_heavy_scene_builds_off_the_ui_thread_and_esc_still_quits(
    start_app: Callable[..., App], scene_copy: Path
):
    """A real + on a scene whose meshes take seconds to build: the frames keep coming (a drag
    moves the light on screen meanwhile, while the message box shows the build), the new
    resolution is drawn once built, a + over the budget of vertices is refused with a
    message, and Esc quits while a build is under way."""
    good = scene_copy.read_text()
    marker = "\nlights:\n"
    assert good.count(marker) == 1
    scene_copy.write_text(good.replace(marker, "\n" + TEAPOTS + marker))
    app = start_app()
    start = app.grab()
    assert _message_pixels(start) == 0, "white in the bottom quarter before any message"
    app.key("plus")
    app.drag(1, 120, 0)
    # drawn before the build ends: an order, not a time (60 s guards against a hang only)
    moved = app.wait_for(lambda image: not np.array_equal(image, start), "the drag while building",
                         timeout=60, settled=False)  # fmt: skip
    assert "building teapot 32" in app.stdout()
    assert "resolution: " not in app.stdout(), \
        "the drag was drawn only once the meshes were built (or they were built too fast to tell)"
    assert _message_pixels(moved) > 50, "the build's progress is not in the message box"
    app.wait_for(lambda image: "resolution: " in app.stdout(), "the build done", timeout=120,
                 settled=False)  # fmt: skip
    assert "teapot 32 (2-256)" in app.stdout()
    # 64: over the budget, refused at once (the keypad's +: after Shift-plus, xdotool's next
    # "plus" reaches pyglet as a bare Shift, as test_app_xvfb's resolution test found)
    app.key("KP_Add")
    app.wait_for(lambda image: "not drawn: the meshes would have" in app.stdout(),
                 "the refusal", timeout=10, settled=False)  # fmt: skip
    app.key("minus")  # back to 16: uploaded already, drawn at once
    app.key("minus")  # 8: a new build, under way when Esc comes
    app.wait_for(lambda image: app.stdout().count("building teapot 8") == 1, "the next build",
                 timeout=10, settled=False)  # fmt: skip
    app.key("Escape")
    assert app.process.wait(20) == 0, app.stderr()
    assert "Traceback" not in app.stderr()


def _message_pixels(image: np.ndarray) -> int:
    """White text (the message box's) in the bottom quarter of the window."""
    bottom = image[-image.shape[0] // 4 :]
    return int(((bottom.min(axis=2) > 200)).sum())
