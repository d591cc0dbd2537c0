"""Offscreen rendering: an EGL context (pyglet's headless mode) and a framebuffer object.

pyglet's headless default framebuffer is RGB565, so every picture is drawn into a
framebuffer object of our own, RGBA8 (or RGBA32F, to see NaN and values above 1) with a
24-bit depth buffer, and read back with glReadPixels into a preallocated array. With
`window.samples` N > 0 the frame is drawn into a second framebuffer of N samples a pixel and
resolved (glBlitFramebuffer) into the RGBA8 one before it is read.

`ensure_context()` switches pyglet to headless mode, which must happen before anything
imports `pyglet.gl` or `pyglet.window`; if a context is already current (an app's window),
that one is used instead. Without EGL it raises `HeadlessUnavailable` with the reason.

`render` and `render_float` reuse a framebuffer per (size, format, samples), keeping the
`MAX_OFFSCREENS` most recently used; a size outside the format's window sizes or a time that
is not finite is a ValueError before anything is drawn.
"""

from __future__ import annotations

import ctypes
import importlib
import math
import sys
import warnings
from collections.abc import Iterable, Iterator
from numbers import Integral, Real
from typing import TYPE_CHECKING

import numpy as np
import pyglet

from eggscene.scene import SAMPLES, WINDOW_SIZES, Scene

if TYPE_CHECKING:
    from eggscene.gl.renderer import Renderer

_window = None  # the hidden headless window that owns the context; kept for the process
_renderers: dict[bool, Renderer] = {}  # by clamp_output; shared by Offscreens given a Scene
MAX_OFFSCREENS = 4
"""Framebuffers `render` and `render_float` keep for reuse, the most recently used first
(two sizes in both formats); an older one is closed when another size is drawn."""
# By (size, float_target, samples), the least recently used first.
_offscreens: dict[tuple[tuple[int, int], bool, int], Offscreen] = {}


class TooManySamples(ValueError):
    """More multisampling asked for than this driver allows (GL_MAX_SAMPLES): known only
    once a context exists, so `eggscene check` cannot tell."""


class HeadlessUnavailable(RuntimeError):
    """No offscreen OpenGL 3.3 context can be made here (no EGL, no driver, or pyglet's
    windowing was set up without headless mode first)."""


def select_headless() -> bool:
    """Choose pyglet's headless (EGL) mode, if pyglet's OpenGL is not loaded yet; whether
    headless mode is now chosen. No context is created (see `ensure_context`)."""
    if "pyglet.gl" not in sys.modules and "pyglet.window" not in sys.modules:
        pyglet.options["headless"] = True
        pyglet.options["shadow_window"] = False  # no context until one is asked for
    return bool(pyglet.options["headless"])


def ensure_context() -> None:
    """Make an OpenGL context current: the existing one, or a new headless (EGL) one.

    Raises
    ------
    HeadlessUnavailable
        with the reason, when EGL or OpenGL 3.3 is not available.
    """
    global _window
    if "pyglet.gl" in sys.modules and pyglet.gl.current_context is not None:
        return
    if not select_headless():
        raise HeadlessUnavailable(
            "pyglet's OpenGL was loaded before headless mode was chosen; call "
            "eggscene.gl.headless.select_headless() before importing pyglet.gl or pyglet.window"
        )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            _window = _create_window()
        except HeadlessUnavailable:
            raise
        except Exception as error:  # pyglet raises many kinds when EGL is missing or fails
            notes = [str(w.message) for w in caught]
            reason = "; ".join([str(error).strip() or type(error).__name__, *notes])
            raise HeadlessUnavailable(
                f"cannot create an offscreen OpenGL context through EGL ({reason})"
            ) from error


def _create_window() -> object:
    """A hidden 16 x 16 headless window: its context is the one we draw with."""
    window = importlib.import_module("pyglet.window").Window(width=16, height=16, visible=False)
    window.switch_to()
    from pyglet.gl import gl_info

    if not gl_info.have_version(3, 3):
        raise HeadlessUnavailable(
            f"OpenGL {'.'.join(map(str, gl_info.get_version()))} from "
            f"{gl_info.get_renderer()}; 3.3 is needed"
        )
    return window


def checked_size(size: object) -> tuple[int, int]:
    """`size` as (width, height) ints; ValueError unless it is two ints (not bools) each in
    the format's window sizes (`eggscene.scene.WINDOW_SIZES`)."""
    low, high = WINDOW_SIZES
    try:
        sides = tuple(size)
    except TypeError:
        sides = ()
    if len(sides) != 2 or not all(
        isinstance(side, Integral) and not isinstance(side, bool) and low <= side <= high
        for side in sides
    ):
        raise ValueError(
            f"size must be (width, height) in pixels, each side {low}..{high}, got {size!r}"
        )
    return int(sides[0]), int(sides[1])


def _checked_time(time: object) -> float:
    if isinstance(time, bool) or not isinstance(time, Real) or not math.isfinite(time):
        raise ValueError(f"time must be a finite number of seconds, got {time!r}")
    return float(time)


def shared_renderer(scene: Scene, clamp_output: bool = True) -> Renderer:
    """The process's renderer in the headless context, set to draw `scene`; it keeps its
    programs and meshes from one call to the next."""
    ensure_context()
    from eggscene.gl.renderer import Renderer

    renderer = _renderers.get(clamp_output)
    if renderer is None:
        renderer = _renderers[clamp_output] = Renderer(scene, clamp_output=clamp_output)
    elif renderer.scene is not scene:
        renderer.set_scene(scene)
    return renderer


class Offscreen:
    """A framebuffer object to draw frames into and read them back, reused across frames.

    Parameters
    ----------
    size : (width, height) in pixels, each side 16..8192 (ValueError otherwise)
    float_target : RGBA32F colour (values as the shader wrote them) instead of RGBA8
    samples : multisampling, one of 0, 2, 4, 8 (ValueError otherwise, or above the driver's
        GL_MAX_SAMPLES); each frame is drawn with that many samples a pixel and resolved

    Examples
    --------
    >>> with Offscreen((800, 800)) as target:       # doctest: +SKIP
    ...     target.draw(scene, time=0.5)
    ...     image = target.read()                    # (800, 800, 3) uint8, top row first
    """

    def __init__(
        self, size: tuple[int, int], float_target: bool = False, samples: int = 0
    ) -> None:
        width, height = checked_size(size)  # a bad size would read as "no EGL" below
        samples = checked_samples(samples)
        ensure_context()
        from pyglet import gl

        self._gl = gl
        self.size = width, height
        self.float_target = float_target
        self.samples = samples
        limit = max_samples()
        if samples > limit:
            raise TooManySamples(
                f"{samples} samples a pixel asked for; this OpenGL "
                f"({gl.gl_info.get_renderer()}) allows at most {limit} (GL_MAX_SAMPLES): "
                f"use --samples {max(s for s in SAMPLES if s <= limit)}"
            )
        color_format = gl.GL_RGBA32F if float_target else gl.GL_RGBA8
        self.fbo = self._color = self._depth = 0
        self._ms_fbo = self._ms_color = self._ms_depth = 0
        self.fbo, self._color, self._depth = self._framebuffer(color_format, 0)
        if samples:  # drawn into, then resolved into self.fbo
            self._ms_fbo, self._ms_color, self._ms_depth = self._framebuffer(color_format, samples)
        dtype = np.float32 if float_target else np.uint8
        # RGB, rows packed tightly: the read then needs only a row flip, ~4x faster at
        # 800 x 800 than reading RGBA and dropping alpha with a strided copy.
        self._pixels = np.empty((height, width, 3), dtype=dtype)  # bottom row first, as GL
        self._pixel_type = gl.GL_FLOAT if float_target else gl.GL_UNSIGNED_BYTE

    def _framebuffer(self, color_format: int, samples: int) -> tuple[int, int, int]:
        """A new framebuffer with colour and 24-bit depth renderbuffers of `samples` samples
        (0: single-sampled): (framebuffer, colour, depth)."""
        gl = self._gl
        width, height = self.size
        fbo = gl.GLuint()
        gl.glGenFramebuffers(1, ctypes.byref(fbo))
        buffers = (gl.GLuint * 2)()
        gl.glGenRenderbuffers(2, buffers)
        names = fbo.value, buffers[0], buffers[1]
        previous = self._bound()
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo.value)
        for rbo, fmt, attachment in (
            (buffers[0], color_format, gl.GL_COLOR_ATTACHMENT0),
            (buffers[1], gl.GL_DEPTH_COMPONENT24, gl.GL_DEPTH_ATTACHMENT),
        ):
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, rbo)
            if samples:
                gl.glRenderbufferStorageMultisample(
                    gl.GL_RENDERBUFFER, samples, fmt, width, height
                )
            else:
                gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, fmt, width, height)
            gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, attachment, gl.GL_RENDERBUFFER, rbo)
        status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, previous)
        if status != gl.GL_FRAMEBUFFER_COMPLETE:
            gl.glDeleteFramebuffers(1, (gl.GLuint * 1)(names[0]))
            gl.glDeleteRenderbuffers(2, (gl.GLuint * 2)(names[1], names[2]))
            self.close()
            what = f"{samples}-sample framebuffer" if samples else "framebuffer"
            raise HeadlessUnavailable(f"{what} incomplete (status 0x{status:x})")
        return names

    def _bound(self) -> int:
        value = self._gl.GLint()
        self._gl.glGetIntegerv(self._gl.GL_FRAMEBUFFER_BINDING, ctypes.byref(value))
        return value.value

    def draw(self, what: Scene | Renderer, time: float = 0.0, **options: object) -> None:
        """Draw a frame: `what` is a Scene (drawn by the shared renderer) or a Renderer;
        `options` go to `Renderer.draw` (light_positions, camera, polygon_mode)."""
        gl = self._gl
        renderer = shared_renderer(what) if isinstance(what, Scene) else what
        previous = self._bound()
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._ms_fbo or self.fbo)
        try:
            renderer.draw(size=self.size, time=time, **options)
            if self._ms_fbo:  # resolve: each pixel the mean of its samples
                width, height = self.size
                gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._ms_fbo)
                gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, self.fbo)
                gl.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height,
                                     gl.GL_COLOR_BUFFER_BIT, gl.GL_NEAREST)  # fmt: skip
        finally:
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, previous)

    def read(self) -> np.ndarray:
        """The last frame: (H, W, 3) uint8 (float32 with `float_target`), top row first.

        A new array each call; the read itself goes into a buffer allocated once.
        """
        gl = self._gl
        previous = self._bound()
        alignment = gl.GLint()
        gl.glGetIntegerv(gl.GL_PACK_ALIGNMENT, ctypes.byref(alignment))
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self.fbo)
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
        width, height = self.size
        gl.glReadPixels(0, 0, width, height, gl.GL_RGB, self._pixel_type, self._pixels.ctypes.data)
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, alignment.value)
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, previous)
        return self._pixels[::-1].copy()

    def close(self) -> None:
        """Free the framebuffers and their renderbuffers."""
        gl = self._gl
        for fbo, color, depth in (
            (self.fbo, self._color, self._depth),
            (self._ms_fbo, self._ms_color, self._ms_depth),
        ):
            if fbo:
                gl.glDeleteFramebuffers(1, (gl.GLuint * 1)(fbo))
                gl.glDeleteRenderbuffers(2, (gl.GLuint * 2)(color, depth))
        self.fbo = self._ms_fbo = 0

    def __enter__(self) -> Offscreen:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


def checked_samples(samples: object) -> int:
    """`samples` as an int; ValueError unless it is one of `eggscene.scene.SAMPLES`."""
    if isinstance(samples, bool) or not isinstance(samples, Integral) or samples not in SAMPLES:
        allowed = ", ".join(map(str, SAMPLES))
        raise ValueError(f"samples must be one of {allowed}, got {samples!r}")
    return int(samples)


def max_samples() -> int:
    """The driver's GL_MAX_SAMPLES (4 on llvmpipe), in the current context."""
    from pyglet import gl

    value = gl.GLint()
    gl.glGetIntegerv(gl.GL_MAX_SAMPLES, ctypes.byref(value))
    return value.value


def _offscreen(size: tuple[int, int], float_target: bool, samples: int = 0) -> Offscreen:
    """The kept framebuffer for (size, format, samples), made on first use; it becomes the
    most recently used, and the least recently used beyond `MAX_OFFSCREENS` is closed."""
    key = (checked_size(size), float_target, checked_samples(samples))
    target = _offscreens.pop(key, None) or Offscreen(*key)
    _offscreens[key] = target  # last: the most recently used
    while len(_offscreens) > MAX_OFFSCREENS:
        _offscreens.pop(next(iter(_offscreens))).close()
    return target


def render(scene: Scene, size: tuple[int, int] | None = None, time: float = 0.0) -> np.ndarray:
    """Draw `scene` offscreen at animation time `time` seconds, with the scene's
    `window.samples` multisampling.

    Parameters
    ----------
    scene : what to draw
    size : (width, height) in pixels, each side 16..8192; default the scene's window size
    time : animation time in seconds, finite

    Returns
    -------
    (H, W, 3) uint8 RGB, top row first

    Raises
    ------
    ValueError
        for a size outside 16..8192 a side (or not two ints), a time that is not finite, or
        `window.samples` above what the driver allows (GL_MAX_SAMPLES)
    """
    time = _checked_time(time)
    size = scene.window.size if size is None else size
    target = _offscreen(size, float_target=False, samples=scene.window.samples)
    target.draw(scene, time)
    return target.read()


def render_float(
    scene: Scene, size: tuple[int, int] | None = None, time: float = 0.0, clamp: bool = False
) -> np.ndarray:
    """Draw `scene` into an RGBA32F target; (H, W, 3) float32, top row first.

    With `clamp=False` (the default) the program's final clamp to [0, 1] is left out (and,
    with gouraud shading, the per-vertex one), so that a NaN or infinity the lighting
    produced shows in the pixels: a clamp would hide it on drivers whose min / max drop
    NaN, as llvmpipe's do. `size` and `time` are as for `render` (ValueError otherwise).
    It is not multisampled, whatever `window.samples` says: each pixel is its centre's value
    as the shader computed it, which is what these checks look at.
    """
    time = _checked_time(time)
    target = _offscreen(scene.window.size if size is None else size, float_target=True)
    target.draw(shared_renderer(scene, clamp_output=clamp), time)
    return target.read()


def render_frames(
    scene: Scene, times: Iterable[float], size: tuple[int, int] | None = None
) -> Iterator[np.ndarray]:
    """`render(scene, size, t)` for each time in `times`, drawn one at a time as the
    iterator is consumed: (H, W, 3) uint8 frames, top row first, each exactly the picture
    `render` gives at its time (one framebuffer, reused)."""
    for time in times:
        yield render(scene, size=size, time=time)
