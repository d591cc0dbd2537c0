"""A screenshot of the real window: `eggscene run` on a virtual X screen, grabbed from the X
server (what the screen shows, HUD and markers included, not what the app says it drew).

    python -m tools.window_shot scenes/two_lights.yaml -o docs/app_hud.png --size 800x800 \\
        --set lights.blue.orbit.azimuth=60

A spinning scene is shot as it is about a second after its first frame; --pause stops the spin
first (the app's Space key), and the shot is then one steady frame, its HUD saying paused.
--pick X,Y Ctrl+clicks window point (X, Y) (top-left origin) once the first frame shows and
shoots once the app has printed the pick's panel (Fig. 2's arrows and the panel):

    python -m tools.window_shot scenes/two_lights.yaml -o docs/app_explain.png --size 800x800 \
        --pick 430,330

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
    pick: tuple[int, int] | None = None,
    compare: list[str] | None = None,
) -> np.ndarray:
    """Run the app on `path` (its window titled `title`) under Xvfb; its window as the X server
    shows it, (H, W, 3) uint8.

    The window and its first drawn frame must show within `timeout` s. Then, if `pause`, Space
    stops the spin. `settle` s later (the HUD's frame time is an average over frames) the shot
    is the first of two equal grabs in a row, a still scene's whole frame; if the scene is still
    moving after STEADY s (it spins), the last grab, the scene at that moment. A paused scene
    that does not hold still within PAUSED_STEADY s is an XScreenError, as every failure is.
    `pick` (x, y), window point, top-left origin: a Ctrl+click there after the first frame,
    and the shot once the app has printed the panel (a pick of the background is an
    XScreenError, with what the app said)."""
    xscreen.require_tools()
    deadline = time.monotonic() + timeout
    with contextlib.ExitStack() as cleanup:  # undone in reverse: the app, its log, Xvfb
        server, display = xscreen.start_xvfb()
        cleanup.callback(xscreen.stop, server)
        log = cleanup.enter_context(tempfile.TemporaryFile())  # the app's stderr: no draining
        out = cleanup.enter_context(tempfile.TemporaryFile()) if pick else subprocess.DEVNULL
        app = subprocess.Popen(
            [sys.executable, "-m", "eggscene", "run", str(path),
             *(f"--set={o}" for o in overrides), *(f"--compare={c}" for c in compare or ())],
            env=xscreen.display_env(display), stdout=out, stderr=log,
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
        if pick is not None:
            _pick(display, window, pick, out, log, deadline, alive)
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


def _pick(display: str, window: str, point: tuple[int, int], out: object, log: object,
          deadline: float, alive: object) -> None:  # fmt: skip
    """Ctrl+click `point` in `window` and wait until the app has printed the panel (its
    stdout in the file `out`); the pointer moved off the window again."""
    xscreen.xdotool(display, "windowfocus", "--sync", window, timeout=xscreen.remaining(deadline))
    xscreen.xdotool(
        display, "mousemove", "--window", window, *point, "keydown", "ctrl", "click", "1",
        "keyup", "ctrl", "mousemove", "--screen", "0", "1900", "1190",
        timeout=xscreen.remaining(deadline),
    )  # fmt: skip
    while True:
        out.seek(0)
        said = out.read().decode(errors="replace")
        if "end of panel" in said:
            return
        if "nothing picked" in said or "background for the CPU reference" in said:
            line = next(t for t in said.splitlines() if "background" in t)
            raise XScreenError(f"--pick {point[0]},{point[1]}: {line}")
        alive()
        if time.monotonic() > deadline:
            raise XScreenError(f"no panel after the pick at {point[0]},{point[1]}"
                               f"{xscreen.tail(log)}")  # fmt: skip
        time.sleep(0.05)


def _parse_point(text: str) -> tuple[int, int]:
    try:
        x, y = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y, e.g. 430,330, not {text!r}") from None
    if x < 0 or y < 0:
        raise argparse.ArgumentTypeError(f"{text}: X and Y count from 0")
    return x, y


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
    parser.add_argument(
        "--pick", type=_parse_point, metavar="X,Y",
        help="Ctrl+click window point X,Y (top-left origin) once the first frame shows and "
        "shoot once the pick's panel is up (Fig. 2's arrows, the terms)",
    )  # fmt: skip
    parser.add_argument(
        "--compare", action="append", default=[], metavar="KEY.PATH=VALUE",
        help="as eggscene run's: the window split, the right side with these overrides",
    )  # fmt: skip
    args = parser.parse_args(argv)
    overrides = list(args.set)
    if args.size:
        overrides.append(f"window.size=[{args.size[0]}, {args.size[1]}]")
    scene = load_or_report(str(args.scene), overrides)
    if scene is None:
        return 1
    try:
        if args.pick and not all(p < s for p, s in zip(args.pick, scene.window.size, strict=True)):
            parser.error(f"argument --pick: {args.pick[0]},{args.pick[1]} is outside the "
                         f"{scene.window.size[0]}x{scene.window.size[1]} window")  # fmt: skip
        image = shoot(args.scene, scene.title, overrides, pause=args.pause, pick=args.pick,
                      compare=args.compare)  # fmt: skip
    except XScreenError as error:
        print(f"window_shot: {error}", file=sys.stderr)
        return 1
    return save_image(image, str(args.output), "window_shot")


if __name__ == "__main__":
    raise SystemExit(main())
