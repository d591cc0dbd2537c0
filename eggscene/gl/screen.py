"""The window's own GL: the framebuffer it asks the screen for, reading it back (the `S`
screenshot) and the vertex batch its HUD text is drawn with; so that `app.window` imports
pyglet's window, text and shapes but not its GL."""

from __future__ import annotations

import numpy as np
import pyglet
from pyglet import gl
from pyglet.graphics import Batch

__all__ = ["Batch", "read_framebuffer", "window_config"]


def window_config() -> gl.Config | None:
    """A double-buffered config with a depth buffer: 24 bits if the screen has it, else 16;
    None when the screen has neither."""
    display = pyglet.display.get_display()
    screen = display.get_default_screen()
    for depth in (24, 16):
        try:
            return screen.get_best_config(gl.Config(double_buffer=True, depth_size=depth))
        except pyglet.window.NoSuchConfigException:
            continue
    return None


def read_framebuffer(width: int, height: int) -> np.ndarray:
    """(H, W, 3) uint8 of the bound framebuffer, top row first."""
    pixels = np.empty((height, width, 3), dtype=np.uint8)
    gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
    gl.glReadPixels(0, 0, width, height, gl.GL_RGB, gl.GL_UNSIGNED_BYTE, pixels.ctypes.data)
    return pixels[::-1]
