"""The interactive window: pyglet events in, controller calls out, the renderer draws.

Everything the user changes lives in plain objects (`controllers.SceneControls`, bound to
buttons by `input.InputMap`; the picked point, `pick_session.PickSession`); this module only
translates pyglet's events into their calls, draws (its text through `gl.labels`), and
reloads the scene file when it changes (`reload.SceneReloader`). A file that does
not load, or loads but cannot be drawn, leaves the last good scene on screen and shows its
problems, in the window and on stderr, until the file is fixed.

Importing this module opens the display (pyglet.window does), so `commands.run` checks for
one first.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import time
from collections.abc import Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import TextIO

import numpy as np
import pyglet
import pyglet.text
from PIL import Image
from pyglet.window import key, mouse

from eggscene.app import hud, layout, panel, save
from eggscene.app.compare import TOGGLE_KEY, CompareView, Viewport, right_live, two_columns
from eggscene.app.controllers import SceneControls, live_scene
from eggscene.app.input import ACTIONS, CTRL_ACTIONS, SHIFT_ACTIONS, InputMap
from eggscene.app.live import Live
from eggscene.app.pick_session import PickSession
from eggscene.app.reload import Failed, FileWatcher, Reloaded, SceneReloader, build_meshes
from eggscene.config.loader import load_scene
from eggscene.cpu.explain import explain_kept
from eggscene.geometry.mesh import Mesh
from eggscene.geometry.transform import angle_at
from eggscene.gl import pick as gl_pick
from eggscene.gl import screen
from eggscene.gl.labels import Backing, LabelLines, TextBox
from eggscene.gl.overlay_shapes import fig2_length, fig5_labels, marker_color
from eggscene.gl.overlays import Overlays
from eggscene.gl.renderer import Renderer
from eggscene.scene import Scene, Shape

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
PANEL_MORE = "... (the whole panel is on stdout)"
STDOUT_COLUMNS = 160  # the two-column panel on stdout: a terminal's width, not the window's


def screenshot_path(scene_path: Path, now: datetime | None = None) -> Path:
    """`<scene stem>-<date>-<time>.png` beside the scene, never overwriting an earlier one."""
    stamp = (now or datetime.now()).strftime("%Y%m%d-%H%M%S")
    path = scene_path.with_name(f"{scene_path.stem}-{stamp}.png")
    n = 1
    while path.exists():
        path = scene_path.with_name(f"{scene_path.stem}-{stamp}-{n}.png")
        n += 1
    return path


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
        self.reloader = SceneReloader(path, scene, overrides, watcher=watcher, background=True,
                                      prepare=lambda s: build_meshes(self.live.apply(s)))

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

    def _set_controls(self, controls: SceneControls) -> None:
        self.controls = controls
        self.input = InputMap(controls)

    def update(self, dt: float) -> None:
        """Every frame: advance the spin unless paused, and look at the scene file."""
        if not self.state.paused:
            self.time += dt
        result = self.reloader.poll()
        if isinstance(result, Reloaded):
            self._reloaded(result.scene, result.meshes)
        elif isinstance(result, Failed):
            self._failed(result, "did not load")

    def _reloaded(self, file_scene: Scene, built: Mapping[Shape, Mesh] | None = None) -> None:
        old = self.scene
        scene = self.live.apply(file_scene)
        try:
            self.renderer.set_scene(scene, built)
        except Exception as error:  # a shader or a mesh that fails must not end the app
            self.renderer.set_scene(old)
            self._failed(self.reloader.reject(f"{type(error).__name__}: {error}"), "cannot draw")
            return
        self._previous, self._fresh = self.controls, True
        self._set_controls(self.controls.reloaded(scene))
        self._reload_right()
        if scene.title != old.title:
            self.set_caption(scene.title)
        if scene.window.size != old.window.size:
            self.set_size(*layout.fit_screen(scene.window.size, _screen_size()))
        self._set_errors("")
        self._loaded_text = _read_text(self.path)
        print(f"{self.path}: reloaded", file=self.out, flush=True)
        for warning in scene.warnings:  # as check, render and run print them
            print(warning.as_warning(), file=self.err, flush=True)

    def _reload_right(self) -> None:
        """The right side loaded again with the file (`--compare`); a right side that does not
        load or draw keeps the last good one, and says why."""
        if self.compare is None or self.right_renderer is None:
            return
        try:
            right = load_scene(self.path, [*self._overrides, *self.compare.overrides])
            self.right_renderer.set_scene(right)
        except Exception as error:  # a SceneError, a shader or a mesh: the last good right
            self.right_renderer.set_scene(self.right)
            print(f"{self.path}: the compared side did not reload; still showing the last "
                  f"good one:\n{error}", file=self.err, flush=True)  # fmt: skip
            return
        self.right = right

    def _failed(self, failure: Failed, what: str) -> None:
        print(f"{self.path} {what}; still showing the last good scene:\n{failure}",
              file=self.err, flush=True)  # fmt: skip
        self._set_errors(f"The scene {what}; showing the last good one:\n{failure}")

    def _set_live(self, live: Live) -> None:
        """Draw the file's scene with the keys' changes `live` from now on; a change that does
        not draw (a mesh too big for the GPU, say) is refused with a message."""
        if live == self.live:
            return
        scene = live.apply(self.reloader.scene)
        try:
            self.renderer.set_scene(scene)
        except Exception as error:
            self.renderer.set_scene(self.scene)
            self.say(f"cannot draw that: {type(error).__name__}: {error}")
            return
        self.live = live
        self._set_controls(self.controls.reloaded(scene))

    def say(self, text: str, shown: str | None = None) -> None:
        """Show `text` (or its short form `shown`) at the bottom of the window for a few
        seconds, and print `text` on stdout."""
        print(text, file=self.out, flush=True)
        shown = text if shown is None else shown
        self.message.set_text(hud.wrap(shown, self._columns()))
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
        file_scene = self.reloader.scene
        if action == "quit":
            if self.picked.kept is not None:
                self.clear_pick()
            else:
                self.close()
        elif action == "pick":
            self.picked.arm()
            self.say("click a point to explain it (Esc clears it)")
        elif action == "orbits":
            self._set_view(orbits=not self.state.orbits)
        elif action == "reset":
            self.controls.reset()
        elif action == "pause":
            self._set_view(paused=not self.state.paused)
        elif action == "home":
            self.controls.camera.reset()
        elif action == "hud":
            self._set_view(hud=hud.next_hud(self.state.hud))
        elif action == "shading":
            self._set_live(self.live.next_shading(file_scene))
        elif action == "model":
            self._set_live(self.live.other_model(file_scene))
        elif action in ("finer", "coarser"):
            self._set_live(self.live.resolution(file_scene, 2 if action == "finer" else -2))
        elif action == "save":
            self._save_file()
        elif action == "markers":
            self._set_view(markers=not self.state.markers)
        elif action == "normals":
            self._set_view(normals=not self.state.normals)
        elif action == "no_normals":
            self._set_live(self.live.other_normals())
            self.say("lit with normals: none (Fig. 3)" if self.live.no_normals
                     else "lit with the scene's normals")  # fmt: skip
        elif action in ("line", "point", "fill"):
            self._set_view(polygon_mode=action)
        elif action == "screenshot":
            self._screenshot = "bare"  # the picture alone, as `eggscene render` draws it
        elif action == "screenshot_hud":
            self._screenshot = "hud"  # what the window shows
        return pyglet.event.EVENT_HANDLED

    # -- the picked point ----------------------------------------------------------------------

    def clear_pick(self) -> None:
        self.picked.clear()
        self.panel_text.clear()
        self.tips.clear()

    def _pick(self, x: int, y: int, view: np.ndarray, projection: np.ndarray) -> None:
        """Pick what is drawn at window point (x, y) (bottom-left origin, pyglet's): the
        depth buffer says whether anything is and where (unprojected, world space); the CPU
        reference, on the scene as drawn, says what and why, as `eggscene explain` does."""
        width, height = self.get_framebuffer_size()
        fx = min(int(x * width / max(self.width, 1)), width - 1)  # HiDPI: framebuffer pixels
        fy = min(int(y * height / max(self.height, 1)), height - 1)
        depth = gl_pick.read_depth(fx, fy)
        pixel = (fx, height - 1 - fy)  # top-left origin, as explain's --pixel
        if self.compare is not None:  # the point in its side's picture, of that side's size
            port, pixel = self.compare.at(fx, fy, width, height)
            fx, fy, width, height = fx - port.x, fy - port.y, port.width, port.height
            view, projection = self._side_camera(port)
        if depth >= gl_pick.BACKGROUND_DEPTH:
            self.clear_pick()
            self.say(f"pixel {pixel[0]},{pixel[1]}: the background; nothing picked")
            return
        world = gl_pick.unproject(fx, fy, depth, (width, height), view, projection)
        e = self.picked.explain_at(live_scene(self.controls), pixel, (width, height), self.time)
        if e is None:
            self.clear_pick()
            self.say(f"pixel {pixel[0]},{pixel[1]}: the background for the CPU reference")
            return
        apart = float(np.linalg.norm(world - e.sample.point))
        picked = f"picked {e.object} at pixel {pixel[0]},{pixel[1]}"
        self.say(f"{picked} of {width}x{height}: P = {panel.vector(e.sample.point)}; the depth "
                 f"buffer's point is {apart:.2g} from it", picked)  # the panel says the rest

    def _update_pick(self, view: np.ndarray, positions: dict) -> None:
        """Explain the kept point again if a light, the camera or the object moved."""
        if self.picked.kept is None:
            return
        moved = self.picked.follow(self.scene, lambda: live_scene(self.controls), view,
                                   positions, self.time)  # fmt: skip
        if self.picked.kept is None:  # a reload took the object away
            self.clear_pick()
        elif moved:
            self._layout_panel()

    def _layout_panel(self, force: bool = False) -> None:
        """Lay out the panel's text from the latest explanation: during a drag at most every
        PANEL_REFRESH seconds (unless `force`), else at once."""
        if not self.picked.layout_due(self.input.dragging(), time.perf_counter(), force):
            return
        m = self.margin
        # Bottom right, growing upwards, within the window and below the HUD: wrapped to the
        # window's width and cut to the height left (the whole of it is printed on stdout).
        # (and a line kept free above it for the message that a pick says)
        room = (self.height - 7 * m - self._line_height
                - (self._hud_box[3] if self.show_hud else 0))  # fmt: skip
        lines = layout.fit_lines(self._panel_lines(), self._columns() - 2,
                                 int(room // self._line_height), PANEL_MORE)  # fmt: skip
        columns = max((len(line) for line in lines), default=0)
        x = max(self.width - m - columns * self._char_width, m)
        h = len(lines) * self._line_height
        self.panel_text.show(lines, x, h + 3 * m)
        self._panel_back.place((x - m, 2 * m, columns * self._char_width + 2 * m, h + 2 * m))

    def _panel_lines(self, columns: int | None = None) -> list[str]:
        """The panel: the picked point explained; with `--compare` on both sides, in two
        columns (the right explained at the same surface point, with the same lights), each
        wrapped to half of `columns` characters (default: the window's)."""
        lines = panel.panel_lines(self.picked.explanation, self.picked.scene)
        if self.compare is None or self.right is None or self.picked.kept is None:
            return lines
        right = right_live(self.controls, self.right)
        try:
            e = explain_kept(right, self.picked.kept, self.time)
            right_lines = panel.panel_lines(e, right)
        except Exception as error:  # another shape on the right: no such point there
            right_lines = [f"not explained here: {type(error).__name__}: {error}"]
        heads = ("left: the scene", f"right: {', '.join(self.compare.overrides)}")
        return two_columns(lines, right_lines, heads,
                           self._columns() - 6 if columns is None else columns)  # fmt: skip

    def _print_panel_text(self) -> None:
        """The panel's text on stdout, one block (for a script or a screen test): a header
        with each orbit light's live angles in degrees (as `--set lights[i].orbit.azimuth=`
        takes them), the panel's lines, an end line."""
        if self.picked.kept is None or not self.panel_text.labels:
            return
        # whole, as the window would show it given the room (it may show it wrapped and cut)
        lines = self._panel_lines(STDOUT_COLUMNS)
        orbits = ", ".join(
            f"{name} azimuth {math.degrees(c.azimuth):.9g} elevation "
            f"{math.degrees(c.elevation):.9g}" for name, c in self.controls.lights.items()
        )  # fmt: skip
        print("\n".join([f"panel: {orbits}", *lines, "end of panel"]), file=self.out, flush=True)

    def _draw_fig2(self, view: np.ndarray, projection: np.ndarray) -> None:
        """Fig. 2's arrows at the picked point and their names beside their tips."""
        explanation, arrows = self.picked.explanation, self.picked.arrows
        sample = explanation.sample if explanation is not None else None
        if sample is None or not arrows:
            return
        fov = self.scene.camera.fov_y
        self.overlays.draw_fig2(sample.point, arrows, fov, view, projection)
        eye = np.linalg.inv(view)[:3, 3]
        length = fig2_length(sample.point, eye, fov)
        size = self._overlay_size()
        tips = [panel.window_point(sample.point + 1.08 * length * d, view, projection, size)
                for _, d, _ in arrows]  # fmt: skip
        self.tips.place(self._placed([(label, tip) for (label, _, _), tip
                                      in zip(arrows, tips, strict=True) if tip is not None]))
        self.tips.draw()

    def _taken(self) -> list[layout.Box]:
        """The boxes of the HUD and the panel, which no other label may cover."""
        boxes = [self._hud_box] if self.show_hud else []
        return boxes + ([self._panel_back.box] if self.panel_text.labels else [])

    def _placed(self, texts: list[tuple[str, tuple[float, float]]],
                taken: list[layout.Box] | None = None) -> list[tuple[str, tuple[float, float]]]:
        """`texts` at their points (top left), moved into the window and off the HUD, the
        panel and each other (names at one arrow tip spread apart)."""
        wanted = [(t, p, len(t) * self._char_width, self._line_height) for t, p in texts]
        return layout.place_labels(wanted, (self.width, self.height),
                                   self._taken() if taken is None else taken, self.margin)

    def _draw_fig5(self, view: np.ndarray, projection: np.ndarray) -> None:
        """Fig. 5 for the lights being dragged (every orbit light with `O`)."""
        dragged = set(self.input.dragging())
        orbits, texts = [], []
        for light in self.scene.lights:
            c = self.controls.lights.get(light.name)
            if c is None or not (self.state.orbits or light.name in dragged):
                continue
            # The live angles, plus the speed times the time for a moving light (as `position`).
            azimuth = c.azimuth + angle_at(c.speeds[0], self.time)
            elevation = c.elevation + angle_at(c.speeds[1], self.time)
            color = marker_color(light.diffuse, light.enabled)
            orbits.append((c.center, c.radius, azimuth, elevation, color))
            if self.show_hud:  # text, as the HUD's: none with the HUD off (H), arcs only
                texts += fig5_labels(c.center, c.radius, azimuth, elevation)
        if not orbits and not self.angles.labels:
            return
        self.overlays.draw_fig5(orbits, view, projection)
        size = self._overlay_size()
        placed = [(t, panel.window_point(p, view, projection, size)) for t, p in texts]
        tips = [(*p, len(t) * self._char_width, self._line_height)
                for t, p in self.tips.placed_texts()] if self.picked.arrows else []
        taken = self._taken() + [(x, y - h, w, h) for x, y, w, h in tips]
        self.angles.place(self._placed([(t, p) for t, p in placed if p is not None], taken))
        self.angles.draw()

    def _set_view(self, **changes: object) -> None:
        self.state = dataclasses.replace(self.state, **changes)

    def on_resize(self, width: int, height: int) -> None:
        super().on_resize(width, height)
        if hasattr(self, "errors"):  # some platforms resize inside Window.__init__
            self._layout_errors()

    def on_close(self) -> None:
        self.reloader.close()
        super().on_close()
        pyglet.app.exit()

    def close(self) -> None:
        # Closed by the program, not the user (on_close is not called then): the reload
        # thread must stop too, or it polls the file for the rest of the process.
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
            self._failed(self.reloader.reject(f"{type(error).__name__}: {error}"), "cannot draw")
            self._draw_scene()
        self._fresh = False
        if self._screenshot == "bare":  # before any overlay or text: the picture alone
            self._screenshot = None
            self._save_screenshot()
        request = self.picked.take_request()
        if request is not None:  # the scene's depth is in the buffer now
            self._pick(*request, *self._camera)
        self._update_pick(self._camera[0], self._positions)
        self._layout_panel(force=not self.input.dragging())  # catch up once the drag stops
        if self.picked.print_pending:
            self.picked.print_pending = False
            self._layout_panel(force=True)
            self._print_panel_text()
        with self._left_viewport():
            self._draw_fig2(*self._camera)
            self._draw_fig5(*self._camera)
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

    def _side_camera(self, port: Viewport) -> tuple[np.ndarray, np.ndarray]:
        """(view, projection) of one side: the window's camera, at that side's aspect."""
        camera = self.controls.camera
        aspect = port.width / max(port.height, 1)
        return camera.view_matrix(), camera.projection_matrix(aspect)

    def _draw_sides(self) -> None:
        """`--compare`: the left side and the right, each in its viewport (split) or each
        beyond the divider (wipe), with one camera and the same light positions."""
        width, height = self.get_framebuffer_size()
        ports = self.compare.viewports(width, height)
        positions = self.controls.light_positions(self.time)
        self.controls.camera.aspect = ports[0].width / max(ports[0].height, 1)
        for port, renderer in zip(ports, (self.renderer, self.right_renderer), strict=True):
            view, projection = self._side_camera(port)
            with screen.Scissor(port.shown):
                renderer.draw(size=(port.width, port.height), time=self.time,
                              light_positions=positions, camera=(view, projection),
                              polygon_mode=self.state.polygon_mode,
                              origin=(port.x, port.y))  # fmt: skip
        self._camera, self._positions = self._side_camera(ports[0]), positions
        if self.compare.mode == "wipe":
            screen.draw_divider(ports[1].shown[0], height)

    def _draw_scene(self) -> None:
        if self.compare is not None and self.right_renderer is not None:
            self._draw_sides()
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

    def _overlay_size(self) -> tuple[int, int]:
        """The size, in window units, of the picture the overlays' labels are placed on: the
        window, or its left side when split (which starts at the window's left edge)."""
        if self.compare is None or self.compare.mode != "split":
            return self.width, self.height
        width, height = self.get_framebuffer_size()
        left = self.compare.viewports(width, height)[0]
        return round(left.width * self.width / max(width, 1)), self.height

    def _left_viewport(self) -> screen.Viewport | contextlib.nullcontext:
        """The overlays' viewport: the whole window, or the left side's when split."""
        if self.compare is None or self.compare.mode != "split":
            return contextlib.nullcontext()
        left = self.compare.viewports(*self.get_framebuffer_size())[0]
        return screen.Viewport((left.x, left.y, left.width, left.height))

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
        width, height = self.get_framebuffer_size()
        path = screenshot_path(self.path)
        try:
            Image.fromarray(screen.read_framebuffer(width, height)).save(path)
        except OSError as error:
            print(f"screenshot not saved: {error}", file=self.err, flush=True)
            return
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
