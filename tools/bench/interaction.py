"""Interaction: a drag through the app's own window, headless, with every buffer upload
counted."""

from __future__ import annotations

import math
import statistics
import sys
import time
from collections.abc import Callable

from tools.bench.figures import SCENES, Result, Timing, measure, timing_of


class UploadCounter:
    """Counts every glBufferData / glBufferSubData call made through pyglet's bindings, by
    any module (pyglet's vertex lists for text and shapes, the renderer, the overlays), by
    wrapping the functions where each loaded module holds them."""

    NAMES = ("glBufferData", "glBufferSubData")

    def __init__(self) -> None:
        from pyglet.gl import gl

        self.count = 0
        self._patched: list[tuple[object, str, object]] = []
        originals = [getattr(gl, name) for name in self.NAMES]  # ctypes: not hashable
        for module in list(sys.modules.values()):
            namespace = getattr(module, "__dict__", {})  # not getattr: lazy modules would warn
            for name in self.NAMES:
                original = namespace.get(name)
                if original is not None and any(original is o for o in originals):
                    self._patched.append((module, name, original))
                    setattr(module, name, self._wrap(original))

    def _wrap(self, original: Callable) -> Callable:
        def counted(*args: object) -> object:
            self.count += 1
            return original(*args)

        return counted

    def close(self) -> None:
        for module, name, original in self._patched:
            setattr(module, name, original)


def bench_interaction(quick: bool) -> list[Result]:
    """A drag of 1000 motion events through the app's own window (`app.SceneWindow`, on an
    EGL pbuffer in headless mode, HUD on as it starts), a frame drawn after each, every
    buffer upload counted. Baselines: the bare orbit arithmetic per event, the same window
    drawing with nothing moving per frame, an empty frame for the whole frame; and the
    drag's frame with the HUD and markers against both off, and with a picked point's panel
    against without, each pair in alternating rounds."""
    import io

    import pyglet
    from pyglet import gl
    from pyglet.window import mouse

    from eggscene import load_scene
    from eggscene.app.orbit import OrbitController
    from eggscene.app.window import SceneWindow
    from eggscene.gl import headless

    path = SCENES / "two_lights.yaml"
    scene = load_scene(path)
    events = 100 if quick else 1000
    headless.ensure_context()
    shared = pyglet.gl.current_context  # the one the other sections' renderers live in
    window = SceneWindow(path, scene, out=io.StringIO(), err=io.StringIO())
    pyglet.clock.unschedule(window.update)  # no file polling or spin clock in the loop
    for _ in range(3):  # warm: the program, the meshes and the HUD's glyphs exist
        window.on_draw()
    gl.glFinish()

    def drawn(still: bool, count: int = events
              ) -> tuple[list[float], list[float], list[float], int, int]:  # fmt: skip
        events_s, python_s, frame_s = [], [], []
        counter = UploadCounter()
        meshes = window.renderer.upload_count
        try:
            for i in range(count):
                buttons = mouse.LEFT if i % 4 < 2 else mouse.RIGHT
                start = time.perf_counter()
                if not still:
                    window.on_mouse_drag(400, 400, 3, 1 if i % 2 else -1, buttons, 0)
                mid = time.perf_counter()
                window.on_draw()
                drawn_at = time.perf_counter()
                gl.glFinish()  # the frame, not just its submission
                end = time.perf_counter()
                events_s.append(mid - start)
                python_s.append(drawn_at - mid)
                frame_s.append(end - mid)
        finally:
            counter.close()
        return events_s, python_s, frame_s, counter.count, window.renderer.upload_count - meshes

    _, still_python, _, still_uploads, _ = drawn(still=True)
    event_s, python_s, frame_s, uploads, mesh_uploads = drawn(still=False)
    window.show_hud = False  # the HUD's text is the only thing that changes besides uniforms
    *_, bare_uploads, _ = drawn(still=False)

    window.clear_pick()
    window.close()

    # The drag's frame in three states, each in a window of its own, the windows taking
    # turns frame by frame (the machine is shared: its load changes within seconds, so only
    # frames drawn side by side compare): the HUD and the light markers off, both on (as
    # the window opens), and both on with a picked point, its panel and Fig. 2 (explained
    # again for that one point at each event).
    states = ("off", "on", "picked")
    windows = {}
    for name in states:
        w = SceneWindow(path, scene, out=io.StringIO(), err=io.StringIO())
        pyglet.clock.unschedule(w.update)
        w.show_hud = name != "off"
        w._set_view(markers=name != "off")
        w.on_draw()
        if name == "picked":
            w.on_mouse_press(400, 500, mouse.LEFT, pyglet.window.key.MOD_CTRL)  # on the egg
            w.on_mouse_release(400, 500, mouse.LEFT, pyglet.window.key.MOD_CTRL)
            w.on_draw()
            assert w.picked.kept is not None, "the pick missed the egg"
        windows[name] = w
    rounds, per_round = (3, 20) if quick else (10, 60)
    samples: dict[str, list[float]] = {name: [] for name in states}
    medians: dict[str, list[float]] = {name: [] for name in states}
    updates = windows["picked"].picked.updates
    for r in range(rounds):
        frames: dict[str, list[float]] = {name: [] for name in states}
        for i in range(per_round):
            buttons = mouse.LEFT if i % 4 < 2 else mouse.RIGHT
            k = (r * per_round + i) % len(states)  # each state first in turn
            for name in states[k:] + states[:k]:
                w = windows[name]
                w.switch_to()
                w.on_mouse_drag(400, 400, 3, 1 if i % 2 else -1, buttons, 0)
                start = time.perf_counter()
                w.on_draw()
                gl.glFinish()
                frames[name].append(time.perf_counter() - start)
        for name in states:
            samples[name] += frames[name]
            medians[name].append(statistics.median(frames[name]))
    panel_updates = (windows["picked"].picked.updates - updates) / (rounds * per_round)
    for w in windows.values():
        w.clear_pick()
        w.close()
    shared.set_current()  # back to the headless context for the later sections

    def ratios(name: str, baseline: str) -> dict[str, float]:
        """The range of the per-round ratios of the medians."""
        per_round = [a / b for a, b in zip(medians[name], medians[baseline], strict=True)]
        return {"round_ratio_min": min(per_round), "round_ratio_max": max(per_round),
                "round_ratio_median": statistics.median(per_round)}  # fmt: skip

    orbit = OrbitController(10.0, 0.5, 0.3, math.radians(0.5))

    def bare_orbit() -> None:
        for i in range(events):
            orbit.drag(3, 1 if i % 2 else -1)
            orbit.position()

    bare = measure(bare_orbit, 5)
    bare = Timing(bare.median / events, bare.p25 / events, bare.p75 / events, bare.runs)
    target = headless.Offscreen(scene.window.size)

    def empty() -> None:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glFinish()

    empty_frame = measure(empty, 20)
    target.close()
    return [
        Result(
            "interaction",
            f"drag: Python per motion event, app window ({events} events)",
            timing_of(event_s),
            "bare orbit arithmetic per event",
            bare,
        ),
        Result(
            "interaction",
            "drag: Python per frame (on_draw, HUD on), lights moving",
            timing_of(python_s),
            "the same, nothing moving",
            timing_of(still_python),
        ),
        Result(
            "interaction",
            "drag: frame with moved lights, 800x800 (on_draw + glFinish)",
            timing_of(frame_s),
            "empty frame (clear + glFinish)",
            empty_frame,
            goal="no vertex-buffer uploads of the scene while dragging (none at all, HUD off)",
            met=mesh_uploads == 0 and bare_uploads == 0,
            extra={
                "uploads": mesh_uploads,
                "all_buffer_uploads_hud_off": bare_uploads,
                "all_buffer_uploads_per_frame": uploads / events,  # the HUD's text
                "all_buffer_uploads_per_still_frame": still_uploads / events,
            },
        ),
        Result(
            "interaction",
            "drag: frame with the HUD and markers, 800x800 (on_draw + glFinish)",
            timing_of(samples["on"]),
            "the same drag, HUD and markers off",
            timing_of(samples["off"]),
            goal="within 20 % of the drag's frame without them",
            met=statistics.median(samples["on"]) <= 1.20 * statistics.median(samples["off"]),
            extra={"rounds": rounds, "frames_per_round": per_round, **ratios("on", "off")},
        ),
        Result(
            "interaction",
            "drag: frame with a pick's live panel, 800x800 (on_draw + glFinish)",
            timing_of(samples["picked"]),
            "the same drag, nothing picked",
            timing_of(samples["on"]),
            goal="within 10 % of the drag's frame without the panel",
            met=statistics.median(samples["picked"]) <= 1.10 * statistics.median(samples["on"]),
            extra={"panel_updates_per_event": panel_updates,
                   "rounds": rounds, "frames_per_round": per_round,
                   **ratios("picked", "on")},  # fmt: skip
        ),
    ]
