"""A screenshot of the real window: `eggscene run` on a virtual X screen, grabbed from the X
server (what the screen shows, HUD and markers included, not what the app says it drew).

    python -m tools.window_shot scenes/two_lights.yaml -o docs/app_hud.png --size 800x800 \\
        --set lights.blue.orbit.azimuth=60

A spinning scene is shot as it is about a second after its first frame; --pause stops the spin
first (the app's Space key), and the shot is then one steady frame, its HUD saying paused.

Needs Xvfb and xdotool (Debian: apt install xvfb xdotool). This is how the README's window
picture is made.
"""

from __future__ import annotations

import argparse
import contextlib
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from eggscene.commands.common import load_or_report, parse_size, save_image
from tools import xscreen
from tools.xscreen import XScreenError


def shows_a_frame(image: np.ndarray) -> bool:
    """Whether `image` ((H, W, 3)) looks drawn: not one flat colour, as a window not drawn yet
    is (X's black, which may be the scene's background too); a drawn one has at least the
    HUD's text. (Not "some of it is the background": in a small window the HUD's translucent
    backing covers all of it.)"""
    return bool((image != image[0, 0]).any())


STEADY = 1.0  # seconds to look for two equal grabs in a row before shooting a moving scene
PAUSED_STEADY = 5.0  # ...and for a paused one, which must hold still


def shoot(
    path: Path,
    title: str,
    overrides: list[str],
    settle: float = 1.0,
    pause: bool = False,
    timeout: float = 30,
) -> np.ndarray:
    """Run the app on `path` (its window titled `title`) under Xvfb; its window as the X server
    shows it, (H, W, 3) uint8.

    The window and its first drawn frame must show within `timeout` s. Then, if `pause`, Space
    stops the spin. `settle` s later (the HUD's frame time is an average over frames) the shot
    is the first of two equal grabs in a row, a still scene's whole frame; if the scene is still
    moving after STEADY s (it spins), the last grab, the scene at that moment. A paused scene
    that does not hold still within PAUSED_STEADY s is an XScreenError, as every failure is."""
    xscreen.require_tools()
    deadline = time.monotonic() + timeout
    with contextlib.ExitStack() as cleanup:  # undone in reverse: the app, its log, Xvfb
        server, display = xscreen.start_xvfb()
        cleanup.callback(xscreen.stop, server)
        log = cleanup.enter_context(tempfile.TemporaryFile())  # the app's stderr: no draining
        app = subprocess.Popen(
            [sys.executable, "-m", "eggscene", "run", str(path),
             *(f"--set={o}" for o in overrides)],
            env=xscreen.display_env(display), stdout=subprocess.DEVNULL, stderr=log,
        )  # fmt: skip
        cleanup.callback(xscreen.stop, app)

        def alive() -> None:
            if app.poll() is not None:
                raise XScreenError(
                    f"the app exited with status {app.returncode}{xscreen.tail(log)}"
                )

        try:
            window = xscreen.find_window(
                display, title, timeout=xscreen.remaining(deadline), alive=alive
            )
        except XScreenError as error:
            if app.poll() is not None:
                raise  # alive()'s, with the app's stderr already
            raise XScreenError(f"{error}{xscreen.tail(log)}") from None
        # the pointer off the window: no drag, no hover
        xscreen.xdotool(
            display, "mousemove", "--screen", "0", "1900", "1190",
            timeout=xscreen.remaining(deadline),
        )  # fmt: skip
        box = xscreen.geometry(display, window, timeout=xscreen.remaining(deadline))

        def take() -> np.ndarray:
            return xscreen.grab(display, box)

        drawn = xscreen.wait_for_grab(
            take, shows_a_frame, xscreen.remaining(deadline), settled=False, alive=alive
        )
        if drawn is None:
            raise XScreenError(f"the window showed no frame in {timeout:g} s{xscreen.tail(log)}")
        if pause:
            xscreen.xdotool(display, "windowfocus", "--sync", window)
            xscreen.xdotool(display, "key", "--clearmodifiers", "space")
        time.sleep(settle)
        steady = PAUSED_STEADY if pause else STEADY
        image = xscreen.wait_for_grab(take, shows_a_frame, steady, settled=True, alive=alive)
        if image is None and pause:
            raise XScreenError(
                f"the paused window did not hold still for {steady:g} s{xscreen.tail(log)}"
            )
        if image is None:
            alive()
            image = take()
            if not shows_a_frame(image):
                raise XScreenError(f"the window went blank{xscreen.tail(log)}")
        return image.astype(np.uint8)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.window_shot",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scene", type=Path, help="the scene file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="the PNG to write")
    parser.add_argument(
        "--size", type=parse_size, metavar="WxH", help="the window's size (else the file's)"
    )
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY.PATH=VALUE", help="as eggscene's"
    )
    parser.add_argument(
        "--pause",
        action="store_true",
        help="press Space (pause the spin) once the first frame shows, and shoot the still frame"
        " (its HUD says paused); without it a spinning scene is shot as it is a second later",
    )
    args = parser.parse_args(argv)
    overrides = list(args.set)
    if args.size:
        overrides.append(f"window.size=[{args.size[0]}, {args.size[1]}]")
    scene = load_or_report(str(args.scene), overrides)
    if scene is None:
        return 1
    try:
        image = shoot(args.scene, scene.title, overrides, pause=args.pause)
    except XScreenError as error:
        print(f"window_shot: {error}", file=sys.stderr)
        return 1
    return save_image(image, str(args.output), "window_shot")


if __name__ == "__main__":
    raise SystemExit(main())
