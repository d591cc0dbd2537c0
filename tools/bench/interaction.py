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
    drawing with nothing moving per frame, an empty frame for the whole frame."""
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

    def drawn(still: bool) -> tuple[list[float], list[float], list[float], int, int]:
        events_s, python_s, frame_s = [], [], []
        counter = UploadCounter()
        meshes = window.renderer.upload_count
        try:
            for i in range(events):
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
    # The same drag with a picked point, its panel (and Fig. 2) explained again for
    # that one point at each event, against the same drag without, measured back to back.
    window.show_hud = True
    *_, unpicked_s, _, _ = drawn(still=False)
    window.on_mouse_press(400, 500, mouse.LEFT, pyglet.window.key.MOD_CTRL)  # on the egg
    window.on_mouse_release(400, 500, mouse.LEFT, pyglet.window.key.MOD_CTRL)
    window.on_draw()
    assert window.picked.kept is not None, "the pick missed the egg"
    updates = window.picked.updates
    *_, picked_s, _, _ = drawn(still=False)
    panel_updates = window.picked.updates - updates
    window.clear_pick()
    window.close()
    shared.set_current()  # back to the headless context for the later sections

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
            "drag: frame with a pick's live panel, 800x800 (on_draw + glFinish)",
            timing_of(picked_s),
            "the same drag, nothing picked",
            timing_of(unpicked_s),
            goal="within 10 % of the drag's frame without the panel",
            met=statistics.median(picked_s) <= 1.10 * statistics.median(unpicked_s),
            extra={"panel_updates_per_event": panel_updates / events},
        ),
    ]
