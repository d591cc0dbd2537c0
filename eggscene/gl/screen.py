"""The window's own GL: the framebuffer it asks the screen for, reading it back (the `S`
screenshot) and the vertex batch its HUD text is drawn with; so that `app.window` imports
pyglet's window, text and shapes but not its GL."""

from __future__ import annotations

import numpy as np
import pyglet
from pyglet import gl
from pyglet.graphics import Batch

__all__ = ["Batch", "Scissor", "Viewport", "draw_divider", "read_framebuffer", "window_config"]


def window_config(samples: int = 0) -> gl.Config | None:
    """A double-buffered config with a depth buffer: 24 bits if the screen has it, else 16;
    with `samples` > 0, multisampled with at least that many samples a pixel if the screen
    has such a config (`Config.samples` says what was given: 0 when none had them). None when
    the screen has no depth buffer at all."""
    display = pyglet.display.get_display()
    screen = display.get_default_screen()
    wanted = [samples, 0] if samples else [0]
    for n in wanted:
        for depth in (24, 16):
            template = gl.Config(double_buffer=True, depth_size=depth,
                                 sample_buffers=1 if n else 0, samples=n)  # fmt: skip
            try:
                return screen.get_best_config(template)
            except pyglet.window.NoSuchConfigException:
                continue
    return None


def read_framebuffer(width: int, height: int) -> np.ndarray:
    """(H, W, 3) uint8 of the bound framebuffer, top row first."""
    pixels = np.empty((height, width, 3), dtype=np.uint8)
    gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
    gl.glReadPixels(0, 0, width, height, gl.GL_RGB, gl.GL_UNSIGNED_BYTE, pixels.ctypes.data)
    return pixels[::-1]


class Scissor:
    """`with Scissor((x, y, width, height)):` drawing (and clearing: glClear ignores the
    viewport) only inside that box of the framebuffer, bottom-left origin; off again after."""

    def __init__(self, box: tuple[int, int, int, int]) -> None:
        self.box = box

    def __enter__(self) -> Scissor:
        gl.glEnable(gl.GL_SCISSOR_TEST)
        gl.glScissor(*self.box)
        return self

    def __exit__(self, *_: object) -> None:
        gl.glDisable(gl.GL_SCISSOR_TEST)


class Viewport:
    """`with Viewport((x, y, width, height)):` drawing (an overlay) into that part of the
    framebuffer, bottom-left origin; the viewport before it back after."""

    def __init__(self, box: tuple[int, int, int, int]) -> None:
        self.box = box
        self._saved = (gl.GLint * 4)()

    def __enter__(self) -> Viewport:
        gl.glGetIntegerv(gl.GL_VIEWPORT, self._saved)
        gl.glViewport(*self.box)
        return self

    def __exit__(self, *_: object) -> None:
        gl.glViewport(*self._saved)


def draw_divider(x: int, height: int, width: int = 2) -> None:
    """A white vertical line `width` pixels wide left of framebuffer column `x` (the wipe's
    divider), drawn by clearing that strip: no program, no vertices."""
    color = (gl.GLfloat * 4)()
    gl.glGetFloatv(gl.GL_COLOR_CLEAR_VALUE, color)
    with Scissor((max(x - width // 2, 0), 0, width, height)):
        gl.glClearColor(1.0, 1.0, 1.0, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT)
    gl.glClearColor(*color)
