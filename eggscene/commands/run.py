"""`eggscene run SCENE [--set ...]`: open a window on the scene; the mouse moves the lights.

pyglet opens the display as soon as `pyglet.window` is imported and then fails with a long
traceback, so the display is looked for first (DISPLAY / WAYLAND_DISPLAY on Linux and the
BSDs); pyglet's own NoSuchDisplayException is still caught for a DISPLAY that names no
server. Either way the user gets one line and exit status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping
from pathlib import Path

from eggscene.commands.common import (
    add_samples_argument,
    add_scene_argument,
    is_shader_exception,
    load_or_report,
    one_line,
    with_samples,
)
from eggscene.commands.compare import add_compare_argument, load_sides

EXIT_NO_DISPLAY = 2


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    add_compare_argument(parser)
    add_samples_argument(parser)


def no_display_message(detail: str = "") -> str:
    """The one line printed when there is no screen to open a window on."""
    where = f" ({detail})" if detail else ""
    return (
        f"eggscene run: no display to open a window on{where}; draw to a file with "
        "`eggscene render SCENE -o out.png`, or run on a virtual screen: "
        "`xvfb-run eggscene run SCENE`"
    )


def display_missing(environ: Mapping[str, str] = os.environ) -> str | None:
    """Why there is surely no display here, or None if there may be one.

    Only X11/Wayland platforms say so through the environment; macOS and Windows always
    have a display as far as this check can tell.
    """
    x11 = sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd"))
    if x11 and not environ.get("DISPLAY") and not environ.get("WAYLAND_DISPLAY"):
        return "DISPLAY and WAYLAND_DISPLAY are not set"
    return None


def _is_no_display(error: BaseException) -> bool:
    """pyglet has two NoSuchDisplayException classes (pyglet.window's and the X11 one)."""
    return any(cls.__name__ == "NoSuchDisplayException" for cls in type(error).__mro__)


def run(args: argparse.Namespace) -> int:
    reason = display_missing()
    if reason:
        print(no_display_message(reason), file=sys.stderr)
        return EXIT_NO_DISPLAY
    from eggscene.app.reload import FileWatcher

    args.overrides = with_samples(args.overrides, getattr(args, "samples", None))

    watcher = FileWatcher(args.scene)  # before loading: an edit from now on is seen
    compare = getattr(args, "compare", [])
    right = None
    if compare:
        sides = load_sides(args.scene, args.overrides, compare)
        if sides is None:
            return 1
        scene, right = sides
    else:
        scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    try:
        from eggscene.app import window as app

        return app.run(Path(args.scene), scene, args.overrides, watcher=watcher,
                       compare=compare, right=right)  # fmt: skip
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as error:  # pyglet's ShaderException is a BaseException
        if not isinstance(error, Exception) and not is_shader_exception(error):
            raise
        if is_shader_exception(error) and not os.environ.get("EGGSCENE_TRACEBACK"):
            print(f"eggscene run: the driver refused a shader: {one_line(error)}",
                  file=sys.stderr)  # fmt: skip
            return 1
        if _is_no_display(error):
            shown = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            print(no_display_message(f"cannot connect to {shown!r}"), file=sys.stderr)
            return EXIT_NO_DISPLAY
        from eggscene.shading.program import ShaderError

        if isinstance(error, ShaderError):
            print(f"eggscene run: {error}", file=sys.stderr)
            return 1
        if os.environ.get("EGGSCENE_TRACEBACK"):
            raise
        # A window system or driver failure (no OpenGL 3.3, no visual...): one line, not
        # pyglet's traceback; EGGSCENE_TRACEBACK=1 shows it for a bug report.
        what = str(error).strip().splitlines()[0] if str(error).strip() else ""
        print(
            f"eggscene run: cannot open the window: {type(error).__name__}"
            f"{': ' + what if what else ''} (EGGSCENE_TRACEBACK=1 shows the traceback)",
            file=sys.stderr,
        )
        return 1
