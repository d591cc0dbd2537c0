"""The exported page: a drag of the bound light in headless Chromium (WebGL2 on SwiftShader),
against the app window's drag frame measured in the same run, with every WebGL upload,
compile and read-back counted."""

from __future__ import annotations

import contextlib
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from tools import web_browser
from tools.bench.figures import SCENES, Result, timing_of

COUNTED = ("bufferData", "bufferSubData", "texImage2D", "compileShader", "linkProgram",
           "readPixels")  # fmt: skip
"""WebGL2 calls counted in the page (`COUNTER`): none of them belongs in a drag's frame."""

COUNTER = """(() => {
  window.__webglCalls = {};
  for (const name of %s) {
    const original = WebGL2RenderingContext.prototype[name];
    WebGL2RenderingContext.prototype[name] = function (...args) {
      window.__webglCalls[name] = (window.__webglCalls[name] || 0) + 1;
      return original.apply(this, args);
    };
  }
})();""" % list(COUNTED)  # noqa: UP031 (a JavaScript template: its braces are not Python's)


def _calls(opened: web_browser.Opened) -> dict[str, int]:
    return dict(opened.page.evaluate("window.__webglCalls"))


def real_drag(opened: web_browser.Opened, events: int) -> tuple[list[float], dict[str, int]]:
    """A left-button drag of `events` motion events through Playwright's mouse (Chromium's
    own input, coalescing and frame scheduling); the interval in seconds between the frames
    that took motion in (the page's `frameLog`), and the WebGL calls counted meanwhile."""
    width, height = (int(v) for v in opened.page.evaluate(
        "[document.getElementById('scene').width, document.getElementById('scene').height]"))
    box = opened.page.locator("#scene").bounding_box()
    x, y = box["x"] + width / 2, box["y"] + height / 2
    mouse = opened.page.mouse
    mouse.move(x, y)
    mouse.down(button="left")
    before, calls = len(opened.page.evaluate("window.eggscene.frameLog()")), _calls(opened)
    for i in range(events):
        mouse.move(x + 3 * (i + 1), y + (1 if i % 2 else -1))
    mouse.up(button="left")
    opened.page.wait_for_timeout(200)  # the last motion's frame
    counted = {k: v - calls.get(k, 0) for k, v in _calls(opened).items() if v != calls.get(k, 0)}
    log = [f for f in opened.page.evaluate("window.eggscene.frameLog()")[before:] if f["motions"]]
    ends = [f["end"] / 1000 for f in log]
    return [b - a for a, b in zip(ends, ends[1:], strict=False)], counted


@contextlib.contextmanager
def window_drags() -> Iterator[Callable[[int], list[float]]]:
    """The app window's drag frame as `interaction` times it (a motion event, on_draw and
    glFinish, 800 x 800, HUD on): a function of the number of events giving seconds each,
    called between the page's rounds so that the machine's load falls on both alike."""
    import io

    import pyglet
    from pyglet import gl
    from pyglet.window import mouse

    from eggscene import load_scene
    from eggscene.app.window import SceneWindow
    from eggscene.gl import headless

    path = SCENES / "two_lights.yaml"
    headless.ensure_context()
    shared = pyglet.gl.current_context
    window = SceneWindow(path, load_scene(path), out=io.StringIO(), err=io.StringIO())
    pyglet.clock.unschedule(window.update)

    def frames(events: int) -> list[float]:
        window.switch_to()
        out = []
        for i in range(events):
            start = time.perf_counter()
            window.on_mouse_drag(400, 400, 3, 1 if i % 2 else -1, mouse.LEFT, 0)
            window.on_draw()
            gl.glFinish()
            out.append(time.perf_counter() - start)
        return out

    try:
        frames(3)  # warm: the program, the meshes and the HUD's glyphs exist
        yield frames
    finally:
        window.close()
        shared.set_current()


def bench_page(quick: bool) -> list[Result]:
    """Drags of the blue light on scenes/two_lights.yaml's page at 800 x 800 (HUD and
    markers on, as it starts): through the page's own loop (`eggscene.benchDrag`: the
    controller, draw() and a one-pixel read that waits for the frame, as the window's
    glFinish) against the window's drag frame; through Playwright's mouse, each frame
    scheduled and composited by Chromium, against that loop; with a picked point explained
    at each event against without; and the same loop on a 512-triangle egg (resolution 16)
    for what SwiftShader's 32,256 triangles cost."""
    from eggscene.web.adapter import load
    from eggscene.web.page import page_html

    events = 40 if quick else 200
    window: list[float] = []

    def ms_list(values: list[float]) -> list[float]:
        return [v / 1000 for v in values]

    with (tempfile.TemporaryDirectory() as folder, web_browser.chromium() as browser,
          window_drags() as window_frames):
        def opened(name: str, sets: tuple[str, ...] = ()) -> web_browser.Opened:
            path = Path(folder) / f"{name}.html"
            path.write_text(page_html(load(SCENES / "two_lights.yaml", sets)), encoding="utf-8")
            return web_browser.open_page(browser, web_browser.url(path), (800, 800),
                                         init_script=COUNTER)  # fmt: skip

        page, coarse = opened("two_lights"), opened("coarse", ("objects.egg.resolution=16",))
        renderer = page.page.evaluate("""(() => { const gl = document.getElementById('scene')
            .getContext('webgl2'); const info = gl.getExtension('WEBGL_debug_renderer_info');
            return info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : '?'; })()""")
        bench = "window.eggscene.benchDrag('left', %d, 3, 1)"
        for o in (page, coarse):
            o.page.evaluate(bench % 10)  # warm
        real_drag(page, 10)
        loop, fine_loop, coarse_loop, real, picked, unpicked = [], [], [], [], [], []
        counted: dict[str, int] = {}
        rounds = 2 if quick else 4
        for _ in range(rounds):  # interleaved, so that the machine's load falls on each alike
            window += window_frames(events // rounds)
            loop += page.page.evaluate(bench % (events // rounds))["frame"]
            fine_loop += page.page.evaluate(bench % (events // rounds // 4))["frame"]
            coarse_loop += coarse.page.evaluate(bench % (events // rounds // 4))["frame"]
            intervals, calls = real_drag(page, events // rounds)
            real += intervals
            unpicked += real_drag(page, events // rounds // 2)[0]
            page.page.evaluate("window.eggscene.explain(400, 300)")  # on the egg
            intervals, picked_calls = real_drag(page, events // rounds // 2)
            picked += intervals
            page.page.keyboard.press("Escape")
            for k, v in [*calls.items(), *picked_calls.items()]:
                counted[k] = counted.get(k, 0) + v
        picked_ok = page.page.evaluate("window.eggscene.explain(400, 300)")["object"] == "egg"
        page.page.keyboard.press("Escape")
    setting = "two_lights, 800x800, " + ("SwiftShader" if "SwiftShader" in renderer else renderer)
    return [
        Result("page", f"drag: page's frame, its own loop ({setting})", timing_of(ms_list(loop)),
               "the window's drag frame, llvmpipe (on_drag + on_draw + glFinish)",
               timing_of(window)),
        Result("page", "drag: page's frame through Playwright's mouse (frame interval)",
               timing_of(real), "the page's own loop", timing_of(ms_list(loop)),
               goal="no WebGL upload, compile or read-back while dragging (a pick's too)",
               met=not counted, extra={"webgl_calls_during_drag": counted, "renderer": renderer}),
        Result("page", "drag: page's frame with a picked point explained at each event",
               timing_of(picked), "the same drag, nothing picked", timing_of(unpicked),
               goal="within 10 % of the drag's frame without the panel",
               met=picked_ok and statistics.median(picked) <= 1.10 * statistics.median(unpicked)),
        Result("page", "drag: page's own loop, the egg's 32,256 triangles",
               timing_of(ms_list(fine_loop)), "the same, resolution 16 (512 triangles)",
               timing_of(ms_list(coarse_loop))),
    ]
