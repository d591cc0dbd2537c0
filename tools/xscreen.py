"""A virtual X screen for the real window: Xvfb on a display number it picks itself, xdotool to
find and drive windows on it, and grabs of what the X server shows.

Shared by tools.window_shot and the screen tests (tests/test_app_xvfb.py).
"""

from __future__ import annotations

import contextlib
import os
import re
import select
import shlex
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from typing import BinaryIO

import numpy as np


class XScreenError(RuntimeError):
    """The virtual screen, its tools or a window on it could not be had; the message says why."""


def require_tools() -> None:
    """Raise XScreenError naming the first of Xvfb, xdotool and Pillow's XCB that is missing."""
    if shutil.which("Xvfb") is None:
        raise XScreenError("Xvfb is not installed (apt install xvfb)")
    if shutil.which("xdotool") is None:
        raise XScreenError("xdotool is not installed (apt install xdotool)")
    from PIL import features

    if not features.check("xcb"):
        raise XScreenError("Pillow was built without XCB: ImageGrab cannot read the X screen")


def start_xvfb(screen: str = "1920x1200x24", timeout: float = 20) -> tuple[subprocess.Popen, str]:
    """A fresh Xvfb with one screen of `screen` (WxHxDEPTH); (process, ':N').

    Xvfb writes its display number to a pipe once it accepts clients (-displayfd); no answer
    within `timeout` seconds is an XScreenError, with the tail of Xvfb's stderr. On any error
    (an interrupt too) the server is stopped and the pipe and the log are closed first.
    """
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise XScreenError("Xvfb is not installed (apt install xvfb)")
    read, write = os.pipe()
    server: subprocess.Popen | None = None
    try:
        with contextlib.ExitStack() as cleanup:
            cleanup.callback(os.close, read)
            try:
                log = cleanup.enter_context(tempfile.TemporaryFile())  # no pipe: no draining
                # -noreset: an X server resets when its last client leaves, and a client
                # connecting meanwhile is refused. Each xdotool call is such a client, so an
                # app starting while xdotool polls for its window could find no display
                # (seen: "cannot connect to ':0'", once in a dozen runs on a loaded machine;
                # measured: 3 of 150 connections refused beside xdotool calls, 0 with it).
                server = subprocess.Popen(
                    [
                        xvfb,
                        "-displayfd",
                        str(write),
                        "-screen",
                        "0",
                        screen,
                        "-nolisten",
                        "tcp",
                        "-noreset",
                    ],
                    pass_fds=(write,),
                    stdout=subprocess.DEVNULL,
                    stderr=log,
                )
            except OSError as error:
                raise XScreenError(f"Xvfb could not be started: {error}") from None
            finally:
                os.close(write)  # Xvfb has its own; ours open would hide its exit from read()
            number, closed = _read_display(read, timeout)
            if not re.fullmatch(rb"\d+\n", number):
                try:
                    exited = server.wait(1) if closed else None  # its status, once it has gone
                except subprocess.TimeoutExpired:
                    exited = None
                if exited is not None:
                    why = f"exited with status {exited}"
                elif closed:
                    why = "it closed the -displayfd pipe without a display number"
                elif number.endswith(b"\n"):
                    why = f"{number!r} is not a display number"
                else:
                    why = f"no display in {timeout} s"
                raise XScreenError(f"Xvfb did not start ({why}){tail(log)}")
            return server, f":{int(number)}"  # the log closes: Xvfb keeps its own descriptor
    except BaseException:
        if server is not None:
            stop(server)
        raise


def _read_display(read: int, timeout: float) -> tuple[bytes, bool]:
    """What Xvfb wrote to the -displayfd pipe `read` up to its newline, within `timeout` s, and
    whether it closed its end (it is exiting)."""
    number, closed, deadline = b"", False, time.monotonic() + timeout
    while not number.endswith(b"\n") and not closed:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([read], [], [], left)[0]:
            break
        chunk = os.read(read, 16)
        closed = not chunk
        number += chunk
    return number, closed


def stop(process: subprocess.Popen, timeout: float = 10) -> None:
    """Terminate `process` and wait for it; kill it if it does not go within `timeout` s."""
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout)


def tail(log: BinaryIO, lines: int = 20) -> str:
    """The last `lines` lines of the binary file `log`, as ':\\n...' for a message, or ''."""
    log.flush()
    log.seek(0)
    text = log.read().decode(errors="replace").rstrip()
    return ":\n" + "\n".join(text.splitlines()[-lines:]) if text else ""


def display_env(display: str) -> dict[str, str]:
    """This process's environment with DISPLAY set to `display` and Wayland's removed (so that
    pyglet opens its window on the X screen)."""
    env = {**os.environ, "DISPLAY": display}
    env.pop("WAYLAND_DISPLAY", None)
    return env


def remaining(deadline: float) -> float:
    """The seconds from now to `deadline` (a time.monotonic() time), at least a moment: the
    timeout for one step of a wait that must end by then."""
    return max(deadline - time.monotonic(), 0.05)


def xdotool(display: str, *args: object, timeout: float = 10, check: bool = True) -> str:
    """xdotool's stdout, run on `display` with `args`, within `timeout` seconds.

    XScreenError, naming the command and with its stderr, when it cannot be run, does not end
    in time or (if `check`) ends with a status other than 0 (e.g. its window has gone)."""
    path = shutil.which("xdotool")
    if path is None:
        raise XScreenError("xdotool is not installed (apt install xdotool)")
    words = [str(arg) for arg in args]
    command = shlex.join(["xdotool", *words])
    try:
        done = subprocess.run(
            [path, *words], env=display_env(display), capture_output=True, text=True,
            timeout=timeout,
        )  # fmt: skip
    except subprocess.TimeoutExpired as error:
        said = _said(error.stderr)
        raise XScreenError(f"{command} did not finish in {timeout:.3g} s{said}") from None
    except OSError as error:
        raise XScreenError(f"{command} could not be run: {error}") from None
    if check and done.returncode != 0:
        said = _said(done.stderr)
        raise XScreenError(f"{command} failed with status {done.returncode}{said}")
    return done.stdout


def _said(stderr: str | bytes | None) -> str:
    """A command's stderr as ':\n...' for a message, or '' when it said nothing."""
    if isinstance(stderr, bytes):  # TimeoutExpired's, even from a text-mode run
        stderr = stderr.decode(errors="replace")
    return f":\n{stderr.rstrip()}" if stderr and stderr.strip() else ""


def find_window(
    display: str, title: str, timeout: float = 30, alive: Callable[[], None] = lambda: None
) -> str:
    """The id of the first visible window titled `title` on `display`. `alive()` is called
    between looks (it raises if the window's process died); XScreenError after `timeout` s,
    each look included (an xdotool that hangs is stopped at the deadline)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        alive()
        found = xdotool(
            display, "search", "--onlyvisible", "--name", re.escape(title),
            timeout=remaining(deadline), check=False,
        ).split()  # fmt: skip
        if found:
            return found[0]
        time.sleep(min(0.1, remaining(deadline)))
    raise XScreenError(f"no window titled {title!r} within {timeout:.3g} s")


def geometry(display: str, window: str, timeout: float = 10) -> tuple[int, int, int, int]:
    """(x, y, width, height) of `window` on the screen, as the X server has it."""
    shell = xdotool(display, "getwindowgeometry", "--shell", window, timeout=timeout).split()
    try:
        found = dict(line.split("=", 1) for line in shell)
        return int(found["X"]), int(found["Y"]), int(found["WIDTH"]), int(found["HEIGHT"])
    except (ValueError, KeyError):
        raise XScreenError(f"xdotool gave no geometry for window {window}: {shell}") from None


def grab(display: str, box: tuple[int, int, int, int]) -> np.ndarray:
    """(H, W, 3) int of the screen's (x, y, width, height) `box`, as the X server shows it;
    XScreenError if the server cannot be read."""
    from PIL import ImageGrab

    x, y, width, height = box
    try:
        image = ImageGrab.grab(bbox=(x, y, x + width, y + height), xdisplay=display)
    except OSError as error:
        raise XScreenError(f"the screen {display} could not be grabbed: {error}") from None
    return np.asarray(image.convert("RGB")).astype(int)


def wait_for_grab(
    take: Callable[[], np.ndarray],
    condition: Callable[[np.ndarray], bool],
    timeout: float,
    settled: bool = True,
    alive: Callable[[], None] = lambda: None,
) -> np.ndarray | None:
    """The first `take()` (a grab) that meets `condition` and (if `settled`) equals the grab
    before it, so that a frame was drawn and nothing is still changing; None after `timeout`
    seconds. `alive()` is called before each grab (it raises if the window's process died)."""
    deadline = time.monotonic() + timeout
    previous = None
    while time.monotonic() < deadline:
        alive()
        image = take()
        same = previous is not None and np.array_equal(image, previous)
        if (same or not settled) and condition(image):
            return image
        previous = image
        time.sleep(0.05)
    return None
