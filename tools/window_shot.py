"""A screenshot of the real window: `eggscene run` on a virtual X screen, grabbed from the X
server (what the screen shows, HUD and markers included, not what the app says it drew).

    python -m tools.window_shot scenes/two_lights.yaml -o docs/app_hud.png --size 800x800 \\
        --set lights.blue.orbit.azimuth=60

Needs Xvfb and xdotool (Debian: apt install xvfb xdotool). This is how the README's window
picture is made.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

from eggscene.loader import load_scene


class ShotError(RuntimeError):
    """The virtual screen or the window could not be had; the message says why."""


def start_xvfb() -> tuple[subprocess.Popen, str]:
    """A fresh Xvfb on a display number it picks itself; (process, ':N')."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise ShotError("Xvfb is not installed (apt install xvfb)")
    read, write = os.pipe()
    server = subprocess.Popen(
        [xvfb, "-displayfd", str(write), "-screen", "0", "1920x1200x24", "-nolisten", "tcp"],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    number, deadline = b"", time.monotonic() + 20
    while not number.endswith(b"\n") and time.monotonic() < deadline:
        chunk = os.read(read, 16)
        if not chunk:
            break
        number += chunk
    os.close(read)
    if not number.strip():
        server.kill()
        raise ShotError("Xvfb did not start")
    return server, f":{int(number)}"


def shoot(scene: Path, out: Path, overrides: list[str], settle: float = 1.5) -> tuple[int, int]:
    """Run the app on `scene` under Xvfb, wait `settle` seconds, grab its window into `out`;
    the window's (width, height)."""
    from PIL import ImageGrab

    xdotool = shutil.which("xdotool")
    if xdotool is None:
        raise ShotError("xdotool is not installed (apt install xdotool)")
    title = load_scene(scene, overrides=overrides).title
    server, display = start_xvfb()
    env = {**os.environ, "DISPLAY": display}
    env.pop("WAYLAND_DISPLAY", None)
    app = subprocess.Popen(
        [sys.executable, "-m", "eggscene", "run", str(scene), *(f"--set={o}" for o in overrides)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:

        def run(*args: str) -> str:
            return subprocess.run(
                [xdotool, *args], env=env, capture_output=True, text=True, check=True, timeout=30
            ).stdout

        try:
            window = run("search", "--sync", "--onlyvisible", "--name", re.escape(title)).split()[0]
        except (subprocess.TimeoutExpired, subprocess.CalledProcessError, IndexError) as error:
            raise ShotError(f"no window appeared: {error}") from None
        # the pointer off the window: no drag, no hover
        run("mousemove", "--screen", "0", "1900", "1190")
        time.sleep(settle)  # the HUD's frame time settles (it averages over frames)
        shell = run("getwindowgeometry", "--shell", window).split()
        found = dict(line.split("=") for line in shell)
        x, y, width, height = (int(found[k]) for k in ("X", "Y", "WIDTH", "HEIGHT"))
        ImageGrab.grab(bbox=(x, y, x + width, y + height), xdisplay=display).save(out)
        if app.poll() is not None:
            raise ShotError(f"the app exited: {app.stderr.read().decode(errors='replace')}")
        return width, height
    finally:
        app.terminate()
        try:
            app.wait(10)
        except subprocess.TimeoutExpired:
            app.kill()
        server.terminate()
        server.wait(10)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.window_shot",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scene", type=Path, help="the scene file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="the PNG to write")
    parser.add_argument("--size", metavar="WxH", help="the window's size (else the file's)")
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY.PATH=VALUE", help="as eggscene's"
    )
    args = parser.parse_args(argv)
    overrides = list(args.set)
    if args.size:
        match = re.fullmatch(r"(\d+)x(\d+)", args.size)
        if not match:
            parser.error(f"--size must be WxH, e.g. 800x600, got {args.size!r}")
        overrides.append(f"window.size=[{match[1]}, {match[2]}]")
    try:
        width, height = shoot(args.scene, args.output, overrides)
    except ShotError as error:
        print(f"window_shot: {error}", file=sys.stderr)
        return 1
    print(f"{args.output}: {width} x {height}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
