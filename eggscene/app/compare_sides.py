"""The window's `--compare` sides: drawing both on one camera, the left side's viewport
and size for the overlays, and loading the right side again with the file.

Functions of the window (its renderers, controls and `compare` view): the GL they need comes
through `gl.screen`, so that only `app.window` imports pyglet.
"""

from __future__ import annotations

import contextlib
from typing import TYPE_CHECKING

import numpy as np

from eggscene.app.compare import Viewport
from eggscene.config.loader import load_scene
from eggscene.gl import screen

if TYPE_CHECKING:  # annotations only: the window imports this module
    from eggscene.app.window import SceneWindow


def reload_right(window: SceneWindow) -> None:
    """The right side loaded again with the file (`--compare`); a right side that does not
    load or draw keeps the last good one, and says why."""
    if window.compare is None or window.right_renderer is None:
        return
    try:
        right = load_scene(window.path, [*window._overrides, *window.compare.overrides])
        window.right_renderer.set_scene(right)
    except Exception as error:  # a SceneError, a shader or a mesh: the last good right
        window.right_renderer.set_scene(window.right)
        print(f"{window.path}: the compared side did not reload; still showing the last "
              f"good one:\n{error}", file=window.err, flush=True)  # fmt: skip
        return
    window.right = right


def side_camera(window: SceneWindow, port: Viewport) -> tuple[np.ndarray, np.ndarray]:
    """(view, projection) of one side: the window's camera, at that side's aspect."""
    camera = window.controls.camera
    aspect = port.width / max(port.height, 1)
    return camera.view_matrix(), camera.projection_matrix(aspect)


def draw_sides(window: SceneWindow) -> None:
    """`--compare`: the left side and the right, each in its viewport (split) or each
    beyond the divider (wipe), with one camera and the same light positions."""
    width, height = window.get_framebuffer_size()
    ports = window.compare.viewports(width, height)
    positions = window.controls.light_positions(window.time)
    window.controls.camera.aspect = ports[0].width / max(ports[0].height, 1)
    for port, renderer in zip(ports, (window.renderer, window.right_renderer), strict=True):
        view, projection = side_camera(window, port)
        with screen.Scissor(port.shown):
            renderer.draw(size=(port.width, port.height), time=window.time,
                          light_positions=positions, camera=(view, projection),
                          polygon_mode=window.state.polygon_mode,
                          origin=(port.x, port.y))  # fmt: skip
    window._camera, window._positions = side_camera(window, ports[0]), positions
    if window.compare.mode == "wipe":
        screen.draw_divider(ports[1].shown[0], height)


def overlay_size(window: SceneWindow) -> tuple[int, int]:
    """The size, in window units, of the picture the overlays' labels are placed on: the
    window, or its left side when split (which starts at the window's left edge)."""
    if window.compare is None or window.compare.mode != "split":
        return window.width, window.height
    width, height = window.get_framebuffer_size()
    left = window.compare.viewports(width, height)[0]
    return round(left.width * window.width / max(width, 1)), window.height


def left_viewport(window: SceneWindow) -> screen.Viewport | contextlib.nullcontext:
    """The overlays' viewport: the whole window, or the left side's when split."""
    if window.compare is None or window.compare.mode != "split":
        return contextlib.nullcontext()
    left = window.compare.viewports(*window.get_framebuffer_size())[0]
    return screen.Viewport((left.x, left.y, left.width, left.height))
