"""The window: a cold `eggscene run` until its first frame is on an Xvfb screen, against a
bare pyglet window's."""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time

from tools.bench.figures import SCENES, Result, measure, timing_of
from tools.bench.startup import eggscene_command, merged_environment, warm_shader_cache

BARE_WINDOW = """
import pyglet
window = pyglet.window.Window(800, 800, caption="bare")
label = pyglet.text.Label("bare pyglet window", x=10, y=10)
@window.event
def on_draw():
    window.clear()
    label.draw()
pyglet.app.run()
"""
"""The floor of a window's first frame: a pyglet window that clears and draws one label."""


def _first_frame(
    command: list[str], display: str, screen: tuple[int, int], env: dict[str, str]
) -> float:
    """Seconds from starting `command` (environment: this process's, DISPLAY `display`,
    updated by `env`; a value None removes the name) to the first grab of the X screen that
    shows a frame (anything but one flat colour), polling the whole screen (the app is its
    only window); the process is then stopped."""
    from tools import xscreen
    from tools.window_shot import shows_a_frame

    environment = merged_environment(xscreen.display_env(display), env)
    box = (0, 0, *screen)
    start = time.perf_counter()
    app = subprocess.Popen(command, env=environment,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        while time.perf_counter() - start < 60:
            if app.poll() is not None:
                raise RuntimeError(f"{command[2:]} exited with status {app.returncode}")
            if shows_a_frame(xscreen.grab(display, box)):
                return time.perf_counter() - start
        raise RuntimeError(f"{command[2:]} showed no frame in 60 s")
    finally:
        xscreen.stop(app)


def bench_window(quick: bool) -> list[Result]:
    """What a user waits for after typing `eggscene run`: a cold process until its first
    frame is on the (virtual, Xvfb) screen, against a bare pyglet window's, each alternating
    with the other. Twice: with Mesa's shader cache off (a first run ever: llvmpipe compiles
    every program at its first draw, some 250 ms of the first frame) and with a warm one (a
    user's every later run; its own cache folder, filled by a first run). The screen is
    grabbed in a loop, so each figure is late by up to one grab (printed)."""
    from tools import xscreen

    xscreen.require_tools()
    runs = 3 if quick else 10
    screen = (1024, 1024)
    run = [*eggscene_command(), "run", str(SCENES / "two_lights.yaml")]
    bare = [sys.executable, "-c", BARE_WINDOW]
    results = []
    server, display = xscreen.start_xvfb(f"{screen[0]}x{screen[1]}x24")
    try:
        grab_time = measure(lambda: xscreen.grab(display, (0, 0, *screen)), 5, 1).median
        with tempfile.TemporaryDirectory() as cache:
            for label, env in (
                ("shader cache off", {"MESA_SHADER_CACHE_DISABLE": "true"}),
                ("shader cache warm", warm_shader_cache(cache)),
            ):  # fmt: skip
                ours: list[float] = []
                floor: list[float] = []
                for _ in range(runs + 1):  # the first pair warms the file (and shader) cache
                    ours.append(_first_frame(run, display, screen, env))
                    floor.append(_first_frame(bare, display, screen, env))
                results.append(Result(
                    "window",
                    f"eggscene run two_lights: first frame on screen (cold process, {label})",
                    timing_of(ours[1:]),
                    "a bare pyglet window's first frame (one label)",
                    timing_of(floor[1:]),
                    extra={"one_grab_ms": grab_time * 1e3},
                ))  # fmt: skip
    finally:
        xscreen.stop(server)
    return results
