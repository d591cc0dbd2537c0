"""The window's picked point: picking what is drawn under the mouse (depth buffer and CPU
reference), following it as the scene moves, and its panel, laid out in the window and
printed on stdout.

The pick's state is `pick_session.PickSession` (`window.picked`); these are the window's
steps around it.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

import numpy as np

from eggscene.app import compare_sides, layout
from eggscene.app.compare import right_live, two_columns
from eggscene.app.controllers import live_scene
from eggscene.gl import pick as gl_pick

if TYPE_CHECKING:  # annotations only: the window imports this module
    from eggscene.app.window import SceneWindow

PANEL_MORE = "... (the whole panel is on stdout)"
STDOUT_COLUMNS = 160  # the two-column panel on stdout: a terminal's width, not the window's


def pick(window: SceneWindow, x: int, y: int, view: np.ndarray, projection: np.ndarray) -> None:
    """Pick what is drawn at window point (x, y) (bottom-left origin, pyglet's): the
    depth buffer says whether anything is and where (unprojected, world space); the CPU
    reference, on the scene as drawn, says what and why, as `eggscene explain` does."""
    from eggscene.app import panel  # the CPU reference: imported at the first pick, not before
    width, height = window.get_framebuffer_size()
    fx = min(int(x * width / max(window.width, 1)), width - 1)  # HiDPI: framebuffer pixels
    fy = min(int(y * height / max(window.height, 1)), height - 1)
    depth = gl_pick.read_depth(fx, fy)
    pixel = (fx, height - 1 - fy)  # top-left origin, as explain's --pixel
    if window.compare is not None:  # the point in its side's picture, of that side's size
        port, pixel = window.compare.at(fx, fy, width, height)
        fx, fy, width, height = fx - port.x, fy - port.y, port.width, port.height
        view, projection = compare_sides.side_camera(window, port)
    if depth >= gl_pick.BACKGROUND_DEPTH:
        window.clear_pick()
        window.say(f"pixel {pixel[0]},{pixel[1]}: the background; nothing picked")
        return
    world = gl_pick.unproject(fx, fy, depth, (width, height), view, projection)
    e = window.picked.explain_at(live_scene(window.controls), pixel, (width, height), window.time)
    if e is None:
        window.clear_pick()
        window.say(f"pixel {pixel[0]},{pixel[1]}: the background for the CPU reference")
        return
    apart = float(np.linalg.norm(world - e.sample.point))
    picked = f"picked {e.object} at pixel {pixel[0]},{pixel[1]}"
    window.say(f"{picked} of {width}x{height}: P = {panel.vector(e.sample.point)}; the depth "
               f"buffer's point is {apart:.2g} from it", picked)  # the panel says the rest


def update_pick(window: SceneWindow, view: np.ndarray, positions: dict) -> None:
    """Explain the kept point again if a light, the camera or the object moved."""
    if window.picked.kept is None:
        return
    moved = window.picked.follow(window.scene, lambda: live_scene(window.controls), view,
                                 positions, window.time)  # fmt: skip
    if window.picked.kept is None:  # a reload took the object away
        window.clear_pick()
    elif moved:
        layout_panel(window)


def layout_panel(window: SceneWindow, force: bool = False) -> None:
    """Lay out the panel's text from the latest explanation: during a drag at most every
    PANEL_REFRESH seconds (unless `force`), else at once."""
    if not window.picked.layout_due(window.input.dragging(), time.perf_counter(), force):
        return
    m = window.margin
    # Bottom right, growing upwards, within the window and below the HUD: wrapped to the
    # window's width and cut to the height left (the whole of it is printed on stdout).
    # (and a line kept free above it for the message that a pick says)
    room = (window.height - 7 * m - window._line_height
            - (window._hud_box[3] if window.show_hud else 0))  # fmt: skip
    lines = layout.fit_lines(panel_lines(window), window._columns() - 2,
                             int(room // window._line_height), PANEL_MORE)  # fmt: skip
    columns = max((len(line) for line in lines), default=0)
    x = max(window.width - m - columns * window._char_width, m)
    h = len(lines) * window._line_height
    window.panel_text.show(lines, x, h + 3 * m)
    window._panel_back.place((x - m, 2 * m, columns * window._char_width + 2 * m, h + 2 * m))


def panel_lines(window: SceneWindow, columns: int | None = None) -> list[str]:
    """The panel: the picked point explained; with `--compare` on both sides, in two
    columns (the right explained at the same surface point, with the same lights), each
    wrapped to half of `columns` characters (default: the window's)."""
    from eggscene.app import panel
    from eggscene.cpu.explain import explain_kept

    lines = panel.panel_lines(window.picked.explanation, window.picked.scene)
    if window.compare is None or window.right is None or window.picked.kept is None:
        return lines
    right = right_live(window.controls, window.right)
    try:
        e = explain_kept(right, window.picked.kept, window.time)
        right_lines = panel.panel_lines(e, right)
    except Exception as error:  # another shape on the right: no such point there
        right_lines = [f"not explained here: {type(error).__name__}: {error}"]
    heads = ("left: the scene", f"right: {', '.join(window.compare.overrides)}")
    return two_columns(lines, right_lines, heads,
                       window._columns() - 6 if columns is None else columns)  # fmt: skip


def print_panel_text(window: SceneWindow) -> None:
    """The panel's text on stdout, one block (for a script or a screen test): a header
    with each orbit light's live angles in degrees (as `--set lights[i].orbit.azimuth=`
    takes them), the panel's lines, an end line."""
    if window.picked.kept is None or not window.panel_text.labels:
        return
    # whole, as the window would show it given the room (it may show it wrapped and cut)
    lines = panel_lines(window, STDOUT_COLUMNS)
    orbits = ", ".join(
        f"{name} azimuth {math.degrees(c.azimuth):.9g} elevation "
        f"{math.degrees(c.elevation):.9g}" for name, c in window.controls.lights.items()
    )  # fmt: skip
    print("\n".join([f"panel: {orbits}", *lines, "end of panel"]), file=window.out, flush=True)
