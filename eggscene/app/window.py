"""The interactive window: pyglet events in, controller calls out, the renderer draws.

Everything the user changes lives in plain objects (`controllers.SceneControls`, bound to
buttons by `input.InputMap`; the picked point, `pick_session.PickSession`); this module only
translates pyglet's events into their calls, draws (its text through `gl.labels`), and
reloads the scene file when it changes (`reload.SceneReloader`). A file that does
not load, or loads but cannot be drawn, leaves the last good scene on screen and shows its
problems, in the window and on stderr, until the file is fixed.

Its steps live beside it, as functions of the window: what each key does (`actions`), the
picked point and its panel (`picking`), Fig. 2 and Fig. 5 over the picture (`figures`), the
`--compare` sides (`compare_sides`), the keys' changes built off the UI thread
(`live_builds`) and the screenshots (`screenshot`); only this module
imports pyglet (the rest of the GL is in `eggscene.gl`).

Importing this module opens the display (pyglet.window does), so `commands.run` checks for
one first.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TextIO

import pyglet
import pyglet.text
from pyglet.window import key, mouse

from eggscene.app import actions, compare_sides, figures, hud, layout, live_builds, picking, save
from eggscene.app.builds import BuildQueue, Request
from eggscene.app.compare import TOGGLE_KEY, CompareView
from eggscene.app.controllers import SceneControls
from eggscene.app.input import ACTIONS, CTRL_ACTIONS, SHIFT_ACTIONS, InputMap
from eggscene.app.live import Live
from eggscene.app.pick_session import PickSession
from eggscene.app.reload import (
    Failed,
    FileWatcher,
    Refused,
    Reloaded,
    SceneReloader,
    build_meshes,
)
from eggscene.app.screenshot import save_screenshot
from eggscene.app.screenshot import screenshot_path as screenshot_path  # the old name, kept
from eggscene.geometry.mesh import Mesh
from eggscene.gl import screen
from eggscene.gl.compile_check import WINDOW_COMPILE_LIMIT, compile_function
from eggscene.gl.labels import Backing, LabelLines, TextBox
from eggscene.gl.overlays import Overlays
from eggscene.gl.renderer import Renderer
from eggscene.scene import Scene, Shape
from eggscene.shading.diagnostics import brief_compile_error
from eggscene.shading.program import ShaderError


def _why(error: Exception) -> str:
    """Why a reloaded scene cannot draw, for its message: a shader's error says it already
    (`my_light.glsl:4: ...`); any other with its type, which is part of what it says."""
    return str(error) if isinstance(error, ShaderError) else f"{type(error).__name__}: {error}"


MOUSE_BUTTONS = ((mouse.LEFT, "left"), (mouse.MIDDLE, "middle"), (mouse.RIGHT, "right"))
KEY_ACTIONS = {getattr(key, name): action for name, action in ACTIONS.items()}
CTRL_KEY_ACTIONS = {getattr(key, name): action for name, action in CTRL_ACTIONS.items()}
SHIFT_KEY_ACTIONS = {getattr(key, name): action for name, action in SHIFT_ACTIONS.items()}
FONT = ["DejaVu Sans Mono", "Menlo", "Consolas", "Liberation Mono", "monospace"]
FONT_SIZE = 10
MARGIN = 8
HUD_REFRESH = 0.25  # seconds between frame-time updates on the HUD: readable, cheap
ERROR_COLOR = (255, 110, 110, 255)
MESSAGE_COLOR = (255, 255, 255, 255)
MESSAGE_SECONDS = 4.0  # how long a message (the screenshot's path, a save) stays
PANEL_BACK, BOX_BACK = (0, 0, 0, 170), (0, 0, 0, 190)
SHADOW = (0, 0, 0, 255)  # the HUD's and the labels' text outline: no band over the picture


class SceneWindow(pyglet.window.Window):
    """A window on one scene file, reloaded when the file changes."""

    def __init__(
        self,
        path: Path,
        scene: Scene,
        overrides: Sequence[str] = (),
        out: TextIO = sys.stdout,
        err: TextIO = sys.stderr,
        watcher: FileWatcher | None = None,
        compare: Sequence[str] = (),
        right: Scene | None = None,
    ) -> None:
        """`compare`: the `--compare` overrides, and `right` the scene with them (loaded by
        the command, which reported its problems): the window then shows both sides."""
        samples = scene.window.samples  # fixed for the window's life: a reload keeps it
        config = screen.window_config(samples)
        width, height = layout.fit_screen(scene.window.size, _screen_size())
        super().__init__(
            width, height, caption=scene.title, resizable=True, vsync=True, config=config
        )
        self.path, self.out, self.err = path, out, err
        if (width, height) != scene.window.size:
            w, h = scene.window.size
            print(f"window {w}x{h} shrunk to {width}x{height} to fit the screen", file=out,
                  flush=True)  # fmt: skip
        if samples and (config is None or config.samples < samples):
            print(f"window.samples {samples}: the screen has no multisampled config with "
                  f"that many samples; drawing with {config.samples if config else 0}",
                  file=err, flush=True)  # fmt: skip
        # HiDPI: the HUD's text and margins follow the display's scale (pyglet's dpi / 96).
        k = hud.text_scale(self.scale)
        self.font_size, self.margin = FONT_SIZE * k, round(MARGIN * k)
        self.live = Live()  # the keys' changes to the file's scene (shading, model, resolution)
        # What the keys asked for last: `live` until the meshes it needs are built, off this
        # thread (`builds`), so that a heavy resolution never stops the frames.
        self.wanted = self.live
        self.builds = BuildQueue()
        # the meshes of a reload waiting for the build queue (`_reloaded`), or None
        self._reload_pending: dict[Shape, Mesh] | None = None
        # the file's latest load failed: a reload that finishes later (one left to the build
        # queue) is drawn, being the last good scene, but does not clear that error
        self._load_failed = False
        self._progress_shown = 0.0
        self.renderer = Renderer(scene)
        # --compare: the right side, drawn with the same controls (camera, lights) as the left
        self._overrides = tuple(overrides)
        self.compare = CompareView(compare) if compare else None
        self.right = right if compare else None
        self.right_renderer = Renderer(right) if self.compare and right is not None else None
        self._loaded_text = _read_text(path)  # what Ctrl+S checks the file against
        self.overlays = Overlays()
        # Watched, loaded and its meshes built in a thread: neither a huge file nor a costly
        # formula may stop the frames (the keys' resolution included, read when it builds).
        self._vetted = scene.lighting.function_source  # the student's text known to compile
        self.reloader = SceneReloader(path, scene, overrides, watcher=watcher, background=True,
                                      prepare=self._prepare)

        self._set_controls(SceneControls.from_scene(scene))
        self.time = 0.0  # animation clock, seconds; stands still while paused
        self.frame_seconds: float | None = None
        self._last_draw: float | None = None
        self._hud_updated = 0.0
        self._screenshot: str | None = None  # "bare" (S) or "hud" (Shift+S): due this frame
        self._fresh = False  # the scene was just reloaded and has not been drawn yet
        self._previous: SceneControls | None = None  # the controls before a reload
        self._hud_frame: float | None = None
        probe = pyglet.text.Label("M" * 32, font_name=FONT, font_size=self.font_size)
        self._char_width = max(probe.content_width / 32, 1.0)  # monospace: one advance
        self._line_height = probe.content_height
        full = hud.hud_lines(self.controls, None, hud.View(), self.input.describe(),
                             self._columns())  # fmt: skip
        self.state = hud.View(hud=layout.hud_mode(width, height, len(full), self._line_height))

        def lines(shadow: bool = False) -> LabelLines:
            return LabelLines(FONT, self.font_size, self._line_height,
                              shadow=SHADOW if shadow else None)  # fmt: skip

        def box(color: tuple[int, int, int, int]) -> TextBox:
            return TextBox(FONT, self.font_size, self.margin, color, BOX_BACK, width)

        # One single-line label per HUD line: while a light is dragged only its own line
        # changes, and laying out one line costs a fraction of relaying the whole multi-line
        # text (measured side by side: 0.2 ms for one line, 1.9 to 2.7 ms for the whole HUD).
        self.hud_lines, self._hud_box = lines(shadow=True), (0.0, 0.0, 0.0, 0.0)
        self.errors, self._error_text = box(ERROR_COLOR), ""
        self.message, self._message_until = box(MESSAGE_COLOR), 0.0
        self.picked = PickSession()
        self.panel_text, self._panel_back = lines(), Backing(PANEL_BACK)
        self.tips = lines(shadow=True)  # the names at Fig. 2's tips
        self.angles = lines(shadow=True)  # Fig. 5's angles
        self.frame_interval = refresh_interval(self)
        # At the frame rate, not `schedule`'s every loop turn, which would spin a core.
        pyglet.clock.schedule_interval(self.update, self.frame_interval)

    # -- state ------------------------------------------------------------------------------

    @property
    def scene(self) -> Scene:
        return self.controls.scene

    @property
    def show_hud(self) -> bool:
        return self.state.hud != "off"

    @show_hud.setter
    def show_hud(self, shown: bool) -> None:
        self._set_view(hud="full" if shown else "off")

    def _prepare(self, scene: Scene) -> dict[Shape, Mesh]:
        """In the reload thread: a student's function whose text changed is compiled first in
        a worker process (`check`'s, with its memory limit and WINDOW_COMPILE_LIMIT seconds),
        so that a file that does not compile, or would take long or all the memory to, never
        reaches the UI thread's compiler and the frames keep coming meanwhile; then the
        meshes are built."""
        source = scene.lighting.function_source
        if scene.lighting.function and source != self._vetted:
            compiled = compile_function(str(self.path), self._overrides,
                                        time_limit=WINDOW_COMPILE_LIMIT)
            if compiled.status == "error":
                raise Refused(compiled.message)
            if compiled.status == "failed":
                raise Refused(f"lighting.function {Path(scene.lighting.function).name}: "
                              f"{compiled.message}")
            self._vetted = source  # "no-gl": no EGL beside this display, compiled here
        return build_meshes(self.live.apply(scene))

    def _set_controls(self, controls: SceneControls) -> None:
        self.controls = controls
        self.input = InputMap(controls)

    def update(self, dt: float) -> None:
        """Every frame: advance the spin unless paused, and look at the scene file."""
        if not self.state.paused:
            self.time += dt
        result = self.reloader.poll()
        if isinstance(result, Reloaded):
            self._load_failed = False
            self._reloaded(result.scene, result.meshes)
        elif isinstance(result, Failed):
            self._failed(result, "did not load")
        live_builds.take_build(self)

    def _reloaded(self, file_scene: Scene, built: Mapping[Shape, Mesh] | None = None) -> None:
        old = self.scene
        scene = self.live.apply(file_scene)
        built = dict(built or {})
        missing = tuple(s for s in scene.shapes() if s not in built
                        and not self.renderer.has_mesh(s))  # fmt: skip
        if missing:  # a key changed them while the reload thread built: the rest built off
            self._reload_pending = built  # this thread too, the reload finished when they are
            self.builds.submit(Request(self.live, file_scene, scene, missing, built, True))
            return
        self._reload_pending = None
        try:
            self.renderer.set_scene(scene, built)
        except Exception as error:  # a shader or a mesh that fails must not end the app
            self.renderer.set_scene(old)
            self._failed(self.reloader.reject(_why(error)), "cannot draw")
            return
        self._previous, self._fresh = self.controls, True
        self._set_controls(self.controls.reloaded(scene))
        compare_sides.reload_right(self)
        if scene.title != old.title:
            self.set_caption(scene.title)
        if scene.window.size != old.window.size:
            self.set_size(*layout.fit_screen(scene.window.size, _screen_size()))
        if not self._load_failed:
            self._set_errors("")
        self._loaded_text = _read_text(self.path)
        print(f"{self.path}: reloaded", file=self.out, flush=True)
        for warning in scene.warnings:  # as check, render and run print them
            print(warning.as_warning(), file=self.err, flush=True)
        if self.wanted != self.live:  # keys pressed while a reload waited: on this one now
            wanted, self.wanted = self.wanted, self.live
            live_builds.set_live(self, wanted)

    def _failed(self, failure: Failed, what: str) -> None:
        self._load_failed = True
        print(f"{self.path} {what}; still showing the last good scene:\n{failure}",
              file=self.err, flush=True)  # fmt: skip
        # the box shows the compiler's first messages only: all of them would fill the window
        self._set_errors(f"The scene {what}; showing the last good one:\n"
                         f"{brief_compile_error(str(failure), errors=1)}")

    def _set_live(self, live: Live) -> None:
        """Draw the file's scene with the keys' changes `live` from now on: at once, or once
        its meshes are built off this thread (`live_builds.set_live`)."""
        live_builds.set_live(self, live)

    def say(self, text: str, shown: str | None = None) -> None:
        """Show `text` (or its short form `shown`) at the bottom of the window for a few
        seconds, and print `text` on stdout."""
        print(text, file=self.out, flush=True)
        self._show_message(text if shown is None else shown)

    def _show_message(self, text: str) -> None:
        """`text` in the message box for a few seconds (not printed: a build's progress)."""
        self.message.set_text(hud.wrap(text, self._columns()))
        self._message_until = time.perf_counter() + MESSAGE_SECONDS

    def _set_errors(self, text: str) -> None:
        self._error_text = text
        self._layout_errors()

    def _layout_errors(self) -> None:
        text = self._error_text
        self.errors.set_text(hud.wrap(text, self._columns()) if text else "")
        self.errors.layout(0, self.width)

    def _columns(self) -> int:
        """Characters across the window inside its margins."""
        return int((self.width - 2 * self.margin) // self._char_width)

    # -- events -----------------------------------------------------------------------------

    def on_mouse_press(self, x: int, y: int, button: int, modifiers: int) -> None:
        if button == mouse.LEFT and self.picked.press(x, y, bool(modifiers & key.MOD_CTRL)):
            return
        for bit, name in MOUSE_BUTTONS:
            if button & bit:
                self.input.press(name)

    def on_mouse_release(self, x: int, y: int, button: int, modifiers: int) -> None:
        if button == mouse.LEFT and self.picked.release():
            return
        if self.input.dragging():
            self.picked.drag_ended()
        for bit, name in MOUSE_BUTTONS:
            if button & bit:
                self.input.release(name)

    def on_mouse_drag(self, x: int, y: int, dx: int, dy: int, buttons: int, modifiers: int) -> None:
        if self.picked.picking:
            buttons &= ~mouse.LEFT
        self.input.drag(
            dx, dy, [name for bit, name in MOUSE_BUTTONS if buttons & bit],
            pan=bool(modifiers & key.MOD_SHIFT), height=self.height,
            alt=bool(modifiers & key.MOD_ALT),
        )  # fmt: skip

    def on_mouse_motion(self, x: int, y: int, dx: int, dy: int) -> None:
        if self.compare is not None and self.compare.mode == "wipe":
            self.compare.move_divider(x, self.width)  # the wipe's divider follows the mouse

    def on_mouse_scroll(self, x: int, y: int, scroll_x: float, scroll_y: float) -> None:
        self.input.scroll(scroll_y)

    def on_key_press(self, symbol: int, modifiers: int) -> bool:
        if modifiers & key.MOD_CTRL:
            action = CTRL_KEY_ACTIONS.get(symbol)
        elif modifiers & key.MOD_SHIFT and symbol in SHIFT_KEY_ACTIONS:
            action = SHIFT_KEY_ACTIONS[symbol]
        else:
            action = KEY_ACTIONS.get(symbol)
        if self.compare is not None and symbol == getattr(key, TOGGLE_KEY) and not (
                modifiers & (key.MOD_CTRL | key.MOD_SHIFT | key.MOD_ALT)):  # fmt: skip
            self.compare.toggle()
            self.say(f"compare: {self.compare.mode}")
            return pyglet.event.EVENT_HANDLED
        actions.act(self, action)
        return pyglet.event.EVENT_HANDLED

    # -- the picked point ----------------------------------------------------------------------

    def clear_pick(self) -> None:
        self.picked.clear()
        self.panel_text.clear()
        self.tips.clear()

    def _set_view(self, **changes: object) -> None:
        self.state = dataclasses.replace(self.state, **changes)

    def on_resize(self, width: int, height: int) -> None:
        super().on_resize(width, height)
        if hasattr(self, "errors"):  # some platforms resize inside Window.__init__
            self._layout_errors()

    def on_close(self) -> None:
        self.builds.close()
        self.reloader.close()
        super().on_close()
        pyglet.app.exit()

    def close(self) -> None:
        # Closed by the program, not the user (on_close is not called then): the reload
        # thread must stop too, or it polls the file for the rest of the process.
        self.builds.close()
        self.reloader.close()
        super().close()

    # -- drawing ----------------------------------------------------------------------------

    def on_draw(self) -> None:
        now = time.perf_counter()
        if self._last_draw is not None:
            dt = now - self._last_draw
            self.frame_seconds = (
                dt if self.frame_seconds is None else 0.9 * self.frame_seconds + 0.1 * dt
            )
        self._last_draw = now
        try:
            self._draw_scene()
        except Exception as error:
            if not self._fresh or self._previous is None:
                raise
            # The reloaded scene loaded but does not draw: back to the last one that did.
            self.renderer.set_scene(self._previous.scene)
            self._set_controls(self._previous)
            self._failed(self.reloader.reject(_why(error)), "cannot draw")
            self._draw_scene()
        self._fresh = False
        if self._screenshot == "bare":  # before any overlay or text: the picture alone
            self._screenshot = None
            self._save_screenshot()
        request = self.picked.take_request()
        if request is not None:  # the scene's depth is in the buffer now
            picking.pick(self, *request, *self._camera)
        picking.update_pick(self, self._camera[0], self._positions)
        picking.layout_panel(self, force=not self.input.dragging())  # catch up once the drag stops
        if self.picked.print_pending:
            self.picked.print_pending = False
            picking.layout_panel(self, force=True)
            picking.print_panel_text(self)
        with compare_sides.left_viewport(self):
            figures.draw_fig2(self, *self._camera)
            figures.draw_fig5(self, *self._camera)
            if self.state.markers:  # under the HUD's text, which has no backing to dim them
                view, projection = self._camera
                positions = self.controls.light_positions(self.time)
                self.overlays.draw_markers(self.scene, positions, view, projection)
        if self.show_hud:
            self._draw_hud(now)
        if self.panel_text.labels:
            self._panel_back.draw()
            self.panel_text.draw()
        if self.errors.text:
            self.errors.draw()
        if self.message.text and now < self._message_until:
            self._draw_message()
        elif self.message.text:
            self.message.set_text("")
        if self._screenshot == "hud":
            self._screenshot = None
            self._save_screenshot()

    def _draw_scene(self) -> None:
        if self.compare is not None and self.right_renderer is not None:
            compare_sides.draw_sides(self)
            return
        width, height = self.get_framebuffer_size()
        camera = self.controls.camera
        camera.aspect = width / max(height, 1)  # the zoom keeps the near plane's corners out
        view, projection = camera.view_matrix(), camera.projection_matrix(width / max(height, 1))
        positions = self.controls.light_positions(self.time)
        self._camera, self._positions = (view, projection), positions
        self.renderer.draw(
            size=(width, height),
            time=self.time,
            light_positions=positions,
            camera=(view, projection),
            polygon_mode=self.state.polygon_mode,
        )
        if self.state.normals:
            self.overlays.draw_normals(self.renderer, self.time, view, projection)

    def _draw_hud(self, now: float) -> None:
        shown = self.frame_seconds
        if now - self._hud_updated < HUD_REFRESH and self.hud_lines.labels:
            shown = self._hud_frame
        else:
            self._hud_updated, self._hud_frame = now, shown
        lines = hud.hud_lines(self.controls, shown, self.state, self.input.describe(),
                              self._columns(), self.input.dragging())  # fmt: skip
        if self.compare is not None and lines:
            lines = [*lines, self.compare.hud_line()]  # what the right side changes
        m = self.margin
        self.hud_lines.show(lines, m, self.height - m)
        width = self.hud_lines.content_width
        height = len(lines) * self._line_height
        # No backing: the text's outline keeps it readable, and the picture keeps its colours.
        self._hud_box = (0, self.height - height - 2 * m, width + 2 * m, height + 2 * m)
        self.hud_lines.draw()

    def _draw_message(self) -> None:
        """The message above the error box (if any) and the pick's panel (if up: the
        message never covers its lines)."""
        bottom = self.errors.back.top if self.errors.text else 0
        if self.panel_text.labels:
            bottom = max(bottom, self._panel_back.top)
        self.message.layout(bottom, self.width)
        self.message.draw()

    def _save_file(self) -> None:
        saved = save.save(self.path, self._loaded_text, self.controls)
        if saved.written:
            self._loaded_text = saved.text
        elif saved.set_line:
            print(saved.set_line, file=self.out, flush=True)
        self.say(saved.message)

    def _save_screenshot(self) -> None:
        pixels = screen.read_framebuffer(*self.get_framebuffer_size())
        path = save_screenshot(pixels, self.path, self.err)
        if path is not None:
            self.say(f"screenshot saved: {path}")


def _screen_size() -> tuple[int, int] | None:
    """The default screen's size in pixels, or None when the display does not say."""
    try:
        found = pyglet.display.get_display().get_default_screen()
    except Exception:  # a platform without the query: the file's size as it is
        return None
    return int(found.width), int(found.height)


def _read_text(path: Path) -> str:
    """The scene file's text as it is now, as Ctrl+S reads it ('' if it cannot be read)."""
    return save.read_text(path)


def refresh_interval(window: pyglet.window.Window) -> float:
    """Seconds per frame at the screen's refresh rate (60 Hz when it does not say, as Xvfb)."""
    try:
        rate = window.screen.get_mode().rate
    except Exception:  # not every platform reports modes
        rate = 0
    return 1.0 / (rate if rate and rate > 0 else 60)


def run(
    path: Path, scene: Scene, overrides: Sequence[str] = (), watcher: FileWatcher | None = None,
    compare: Sequence[str] = (), right: Scene | None = None,
) -> int:
    """Open the window on `scene` (loaded from `path`) and run until it is closed; with
    `compare` (and `right`, the scene with those overrides) on both sides.

    `watcher`, made before `scene` was loaded, sees an edit saved while the window opens.
    """
    window = SceneWindow(path, scene, overrides, watcher=watcher, compare=compare, right=right)
    pyglet.app.run(window.frame_interval)
    return 0
