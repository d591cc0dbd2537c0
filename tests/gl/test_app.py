"""The window's own logic, driven without a screen: `SceneWindow` on pyglet's headless (EGL)
window, its event handlers called directly. The real screen, real input and real grabs are
tests/screen/test_app_xvfb.py's."""

from __future__ import annotations

import io
import shutil
import time
import types
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from eggscene.app.reload import FileWatcher
from eggscene.config.loader import load_scene

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(gl_context, tmp_path: Path) -> Iterator[object]:
    """The app's window on a copy of two_lights.yaml, watching the copy with no delay."""
    import pyglet

    from eggscene.app.window import SceneWindow

    path = tmp_path / "two_lights.yaml"
    shutil.copy(ROOT / "scenes" / "two_lights.yaml", path)
    shared = pyglet.gl.current_context
    win = SceneWindow(
        path, load_scene(path), out=io.StringIO(), err=io.StringIO(),
        watcher=FileWatcher(path, interval=0.0),
    )  # fmt: skip
    pyglet.clock.unschedule(win.update)  # the tests call update themselves
    win.on_draw()
    try:
        yield win
    finally:
        win.close()
        shared.set_current()


def _update_until(win: object, condition: object, timeout: float = 30) -> None:
    """Update `win` until `condition()`; `timeout` s guards against a hang only (it was 3 s,
    which a loaded machine's reload could take)."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "the window did not react to the file"
        win.update(0.0)
        time.sleep(0.01)


def test_a_broken_file_shows_file_line_and_column_in_the_window(window: object):
    path: Path = window.path
    good = path.read_text()
    broken = good.replace("    color: [1, 1, 0]", "    colr: [1, 1, 0]")
    line = broken.splitlines().index("    colr: [1, 1, 0]") + 1
    path.write_text(broken)
    _update_until(window, lambda: window.errors.text)
    # wrapped to the window's width, at spaces or inside the path: compare without them
    shown = "".join(window.errors.text.split())
    assert "didnotload;showingthelastgoodone" in shown
    assert "".join(f"{path}:{line}:5: lights[1].colr: unknown key".split()) in shown
    assert window.scene.lights[1].diffuse == (1.0, 1.0, 0.0), "the last good scene is kept"
    window.on_draw()  # and it still draws

    path.write_text(good.replace("color: [1, 1, 0]", "color: [1, 0, 0]"))
    _update_until(window, lambda: not window.errors.text)
    assert window.scene.lights[1].diffuse == (1.0, 0.0, 0.0)


def test_a_reloaded_scenes_warnings_are_printed_as_check_prints_them(window: object):
    path: Path = window.path
    path.write_text(path.read_text().replace("azimuth: 45", "azimuth: 1.5708"))
    _update_until(window, lambda: "reloaded" in window.out.getvalue())
    (line,) = [w for w in window.err.getvalue().splitlines() if "warning:" in w]
    assert line.startswith(f"{path}:") and "lights[0].orbit.azimuth: warning: 1.5708 looks like " \
        "radians; angles are degrees (did you mean 90?)" in line


def test_dragging_a_light_relays_only_its_own_hud_line(window: object):
    from pyglet.window import mouse

    labels = list(window.hud_lines.labels)
    before = [label.text for label in labels]
    window.on_mouse_drag(400, 400, 20, 0, mouse.LEFT, 0)  # the blue light, 0.5 deg/px
    window.on_draw()
    after = [label.text for label in window.hud_lines.labels]
    assert window.hud_lines.labels == labels, "the same labels, not new ones"
    changed = [i for i, (a, b) in enumerate(zip(before, after, strict=True)) if a != b]
    assert [after[i].split()[0] for i in changed if not after[i].startswith("frame")] == ["blue"]
    # In front of the egg, dragged right: the azimuth falls (issue 15), 45 - 10.
    assert "35.0°" in next(text for text in after if text.startswith("blue"))


def test_the_frame_interval_follows_the_screens_refresh_rate():
    from eggscene.app.window import refresh_interval

    def with_rate(rate: object) -> object:
        mode = types.SimpleNamespace(rate=rate)
        return types.SimpleNamespace(screen=types.SimpleNamespace(get_mode=lambda: mode))

    assert refresh_interval(with_rate(75)) == pytest.approx(1 / 75)
    assert refresh_interval(with_rate(0)) == pytest.approx(1 / 60)  # Xvfb says 0
    assert refresh_interval(with_rate(None)) == pytest.approx(1 / 60)
    broken = types.SimpleNamespace(screen=types.SimpleNamespace(get_mode=lambda: 1 / 0))
    assert refresh_interval(broken) == pytest.approx(1 / 60)


def test_the_huds_text_follows_the_displays_scale(gl_context, tmp_path: Path, monkeypatch):
    """HiDPI: at a display scale of 2 (192 dpi) the HUD's font, margins and character cells
    are twice as large as at 1; the window's own pixels are not touched."""
    import pyglet

    from eggscene.app.window import FONT_SIZE, MARGIN, SceneWindow

    path = tmp_path / "two_lights.yaml"
    shutil.copy(ROOT / "scenes" / "two_lights.yaml", path)
    shared = pyglet.gl.current_context
    cells = {}
    for scale in (1.0, 2.0):
        monkeypatch.setattr(pyglet.window.Window, "scale", property(lambda self, s=scale: s))
        win = SceneWindow(path, load_scene(path), out=io.StringIO(), err=io.StringIO(),
                          watcher=FileWatcher(path, interval=0.0))  # fmt: skip
        pyglet.clock.unschedule(win.update)
        try:
            assert (win.font_size, win.margin) == (FONT_SIZE * scale, MARGIN * scale)
            cells[scale] = (win._char_width, win._line_height)
        finally:
            win.close()
            shared.set_current()
    assert cells[2.0][0] == pytest.approx(2 * cells[1.0][0], rel=0.15)
    assert cells[2.0][1] == pytest.approx(2 * cells[1.0][1], rel=0.15)


def _ctrl_click(win: object, x: int, y: int) -> None:
    """A Ctrl+left click at window point (x, y) (bottom-left origin), then the frame that
    reads the depth there."""
    from pyglet.window import key, mouse

    win.on_mouse_press(x, y, mouse.LEFT, key.MOD_CTRL)
    win.on_mouse_release(x, y, mouse.LEFT, key.MOD_CTRL)
    win.on_draw()


def test_a_ctrl_click_on_the_egg_picks_it_and_shows_explains_numbers(window: object):
    from eggscene.app.controllers import live_scene
    from eggscene.app.panel import panel_lines
    from eggscene.cpu.explain import explain

    _ctrl_click(window, 400, 500)  # 300 px from the top, on the egg
    assert window.picked.kept is not None and window.picked.explanation.object == "egg"
    (fresh,) = explain(live_scene(window.controls), [(400, 299)], (800, 800), window.time)
    lines = [label.text for label in window.panel_text.labels]
    assert lines == panel_lines(fresh, window.scene) and lines[0].startswith("egg at pixel 400,299")
    assert "picked egg at pixel 400,299" in window.out.getvalue()

    _ctrl_click(window, 5, 5)  # the background clears it
    assert window.picked.kept is None and window.panel_text.labels == []


def test_escape_clears_the_pick_before_it_quits(window: object):
    from pyglet.window import key

    _ctrl_click(window, 400, 500)
    window.on_key_press(key.ESCAPE, 0)
    assert window.picked.kept is None and not window.has_exit, "the first Esc clears"


def test_e_then_a_plain_click_picks_and_its_drag_moves_no_light(window: object):
    from pyglet.window import key, mouse

    blue = window.controls.lights["blue"].azimuth
    window.on_key_press(key.E, 0)
    window.on_mouse_press(400, 500, mouse.LEFT, 0)
    window.on_mouse_drag(420, 500, 20, 0, mouse.LEFT, 0)
    window.on_mouse_release(420, 500, mouse.LEFT, 0)
    window.on_draw()
    assert window.picked.explanation.object == "egg"
    assert window.controls.lights["blue"].azimuth == blue, "the picking click drags nothing"


def test_dragging_a_light_updates_the_panel_once_per_change(window: object):
    from pyglet.window import mouse

    from eggscene.app.controllers import live_scene
    from eggscene.cpu.explain import explain

    _ctrl_click(window, 400, 500)
    before = window.picked.updates
    window.on_draw()
    assert window.picked.updates == before, "nothing moved: not recomputed"
    window.on_mouse_drag(400, 400, 20, 0, mouse.LEFT, 0)  # the blue light
    window.on_draw()
    assert window.picked.updates == before + 1
    (fresh,) = explain(live_scene(window.controls), [(400, 299)], (800, 800), window.time)
    got = window.picked.explanation.sample.lights[0]
    assert got.light.name == "blue"
    np.testing.assert_allclose(got.diffuse, fresh.sample.lights[0].diffuse, rtol=1e-12)


def test_fig2s_normal_arrow_is_drawn_where_n_projects(window: object):
    from eggscene.app.panel import window_point
    from eggscene.gl import screen
    from eggscene.gl.overlay_shapes import fig2_length

    window.show_hud = False
    window.on_draw()
    plain = screen.read_framebuffer(800, 800).astype(int)
    _ctrl_click(window, 400, 500)
    shot = screen.read_framebuffer(800, 800).astype(int)
    sample = window.picked.explanation.sample
    view, projection = window._camera
    eye = np.linalg.inv(view)[:3, 3]
    # Half way up N: the arrow's shaft, white, over the blue egg.
    mid = sample.point + 0.5 * fig2_length(sample.point, eye, window.scene.camera.fov_y) * (
        sample.normal
    )
    x, y = window_point(mid, view, projection, (800, 800))
    patch = shot[799 - round(y) - 1 : 799 - round(y) + 2, round(x) - 1 : round(x) + 2]
    before = plain[799 - round(y) - 1 : 799 - round(y) + 2, round(x) - 1 : round(x) + 2]
    assert patch.min(axis=2).max() > 200, "a white pixel of N's shaft near its projection"
    assert before.min(axis=2).max() < 120, "not there without the pick"


def _fig5_arc_points(win: object, name: str) -> list[np.ndarray]:
    """World points along `name`'s Fig. 5 azimuth and elevation arcs, on its orbit sphere."""
    c = win.controls.lights[name]
    center, r, az, el = np.asarray(c.center, dtype=np.float64), c.radius, c.azimuth, c.elevation
    points = []
    for t in np.linspace(0.15, 0.85, 8):
        a = t * az
        points.append(center + r * np.array([np.cos(a), 0.0, np.sin(a)]))
        e = t * el
        points.append(center + r * np.array([np.cos(az) * np.cos(e), np.sin(e),
                                             np.sin(az) * np.cos(e)]))  # fmt: skip
    return points


@pytest.mark.parametrize("how", ["dragged", "O"])
def test_fig5s_angle_arcs_are_drawn_where_they_project_and_not_without_fig5(window: object,
                                                                           how: str):  # fmt: skip
    """The azimuth and elevation arcs lie on the orbit's sphere (not inside the egg at its
    centre): their pixels appear where they project, seen or (dimmed) hidden; none with Fig. 5
    off."""
    from pyglet.window import key, mouse

    from eggscene.app.panel import window_point
    from eggscene.gl import screen

    window.show_hud = False
    window.on_draw()
    plain = screen.read_framebuffer(800, 800).astype(int)
    window.on_draw()
    again = screen.read_framebuffer(800, 800).astype(int)
    assert np.array_equal(plain, again), "Fig. 5 off: nothing drawn"
    if how == "O":
        window.on_key_press(key.O, 0)
    else:
        window.on_mouse_press(400, 400, mouse.LEFT, 0)
        window.on_mouse_drag(400, 400, 0, 0, mouse.LEFT, 0)  # dragging, the light unmoved
        assert "blue" in window.input.dragging()
    window.on_draw()
    shot = screen.read_framebuffer(800, 800).astype(int)
    view, projection = window._camera
    hits = 0
    points = _fig5_arc_points(window, "blue")
    for p in points:
        x, y = window_point(p, view, projection, (800, 800))
        row, col = 799 - round(y), round(x)
        patch = (slice(row - 2, row + 3), slice(col - 2, col + 3))
        changed = np.abs(shot[patch] - plain[patch]).max(axis=2)
        # Blue's own colour; with O, yellow's arcs may lie over it (the eye is level with
        # the horizontal plane, where both azimuth arcs project onto one line).
        colour = shot[patch][..., 2].max() >= 100 or how == "O"
        hits += bool((changed > 40).any() and colour)
    assert hits >= len(points) - 2, f"{hits} of {len(points)} arc points drawn"
    if how == "O":
        window.on_key_press(key.O, 0)
    else:
        window.on_mouse_release(400, 400, mouse.LEFT, 0)
    window.on_draw()
    assert np.array_equal(screen.read_framebuffer(800, 800).astype(int), plain), "Fig. 5 gone"


def _printed_panels(out: str) -> list[tuple[str, list[str]]]:
    """The panel blocks the window printed: (header, lines) each."""
    blocks, lines = [], out.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("panel: "):
            end = lines.index("end of panel", i)
            blocks.append((line, lines[i + 1 : end]))
    return blocks


def test_the_panel_is_printed_on_a_pick_and_at_a_drags_end(window: object):
    from pyglet.window import mouse

    _ctrl_click(window, 400, 500)
    ((header, lines),) = _printed_panels(window.out.getvalue())
    assert lines == [label.text for label in window.panel_text.labels]
    assert "blue azimuth 45 elevation 20" in header
    window.on_mouse_press(400, 400, mouse.LEFT, 0)
    window.on_mouse_drag(420, 400, 20, 0, mouse.LEFT, 0)  # the blue light: 45 - 10 degrees
    window.on_draw()
    assert len(_printed_panels(window.out.getvalue())) == 1, "not while it drags"
    window.on_mouse_release(420, 400, mouse.LEFT, 0)
    window.on_draw()
    (_, (header, lines)) = _printed_panels(window.out.getvalue())
    assert "blue azimuth 35 elevation 20" in header
    assert lines == [label.text for label in window.panel_text.labels]


@pytest.fixture
def builds_on_the_ui_thread(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    """The shapes whose meshes are built on this (the UI) thread from now on."""
    import threading

    from eggscene import geometry

    found: list[object] = []
    build = geometry.build

    def recording(shape: object, dtype: object) -> object:
        if threading.current_thread() is threading.main_thread():
            found.append(shape)
        return build(shape, dtype)

    monkeypatch.setattr(geometry, "build", recording)
    return found


def test_plus_builds_its_meshes_off_the_ui_thread(window: object, builds_on_the_ui_thread):
    """+ asks for the egg at twice its resolution; the window draws the old one until the
    thread has built it, then the new one; - back (the old mesh was freed) the same way; the
    UI thread builds nothing. G (shading: no new mesh) is drawn at once."""
    from eggscene.app import actions
    from eggscene.app.live import Live
    from eggscene.scene.shapes.egg import Egg

    (egg,) = window.scene.shapes()
    actions.act(window, "finer")
    assert window.live == Live() and window.wanted == Live(steps=1)
    assert window.scene.shapes() == {egg}  # still drawn meanwhile
    _update_until(window, lambda: window.live == Live(steps=1), timeout=30)
    finer = Egg(egg.resolution * 2, egg.normals)
    assert window.scene.shapes() == {finer} and window.renderer.has_mesh(finer)
    assert f"resolution: egg {finer.resolution}" in window.out.getvalue()
    window.on_draw()
    actions.act(window, "coarser")
    _update_until(window, lambda: window.live == Live(), timeout=30)
    assert window.scene.shapes() == {egg}
    actions.act(window, "shading")
    assert window.live.shading == "gouraud"  # at once
    window.on_draw()
    assert builds_on_the_ui_thread == []


def test_a_reload_whose_meshes_are_not_built_for_the_keys_finishes_off_the_ui_thread(
    window: object, builds_on_the_ui_thread
):
    """The reload thread built the file's meshes for the keys' changes as they were; the keys
    changed since (here: + drawn meanwhile), so the reload's new shapes are built by the
    queue, and the reload is finished (said, drawn) once they are."""
    from eggscene.app.live import Live

    window.live = window.wanted = Live(steps=1)  # as if + was drawn while the thread built
    path: Path = window.path
    path.write_text(path.read_text().replace("    color: [1, 1, 0]", "    color: [1, 0.5, 0]"))
    reloads = window.out.getvalue().count("reloaded")
    file_scene = load_scene(path)
    window.reloader.scene = file_scene  # what the reloader holds once it has loaded it
    window._reloaded(file_scene, {})  # the thread's meshes were for Live(): none of these
    assert window.out.getvalue().count("reloaded") == reloads  # waits for its meshes
    _update_until(window, lambda: window.out.getvalue().count("reloaded") > reloads, timeout=30)
    assert window.scene.shapes() == Live(steps=1).apply(file_scene).shapes()
    assert builds_on_the_ui_thread == []


def _reload_left_to_the_queue(window: object, old: str, new: str) -> object:
    """The file changed (`old` to `new` in its text) and was loaded; its meshes were built
    for no keys' changes while `+` is drawn, so `_reloaded` leaves it to the build queue."""
    path: Path = window.path
    path.write_text(path.read_text().replace(old, new))
    scene = load_scene(path)
    window.reloader.scene = scene  # what the reloader holds once it has loaded it
    window._reloaded(scene, {})
    assert window._reload_pending is not None
    return scene


def test_a_key_pressed_while_a_reload_waits_is_drawn_when_a_newer_reload_is(window: object):
    """+ pressed while reload 1 waits for its meshes, then the file changes again and reload
    2 (built for the keys as drawn) is drawn first: the + is drawn on reload 2, not lost."""
    from eggscene.app import actions, live_builds
    from eggscene.app.builds import BuildQueue
    from eggscene.app.live import Live
    from eggscene.app.reload import build_meshes

    window.builds.close()
    window.builds = BuildQueue(background=False)  # run_pending builds, on this thread
    window.live = window.wanted = Live(steps=1)
    _reload_left_to_the_queue(window, "    color: [1, 1, 0]", "    color: [1, 0.5, 0]")
    actions.act(window, "finer")
    assert window.wanted == Live(steps=2)
    path: Path = window.path
    path.write_text(path.read_text().replace("    color: [1, 0.5, 0]", "    color: [1, 0.25, 0]"))
    second = load_scene(path)
    window.reloader.scene = second
    window._reloaded(second, build_meshes(window.live.apply(second)))
    window.builds.run_pending()
    for _ in range(3):
        live_builds.take_build(window)
    assert window.live == window.wanted == Live(steps=2)
    assert window.scene.shapes() == Live(steps=2).apply(second).shapes()


def test_a_reload_finished_after_the_file_broke_keeps_the_files_error(window: object):
    """Reload 1 waits for its meshes; the file is then saved broken: when reload 1's meshes
    are built it is drawn (the last good scene) and the broken file's error stays shown."""
    from eggscene.app import live_builds
    from eggscene.app.builds import BuildQueue
    from eggscene.app.live import Live

    window.builds.close()
    window.builds = BuildQueue(background=False)
    window.live = window.wanted = Live(steps=1)
    first = _reload_left_to_the_queue(window, "    color: [1, 1, 0]", "    color: [1, 0.5, 0]")
    path: Path = window.path
    path.write_text(path.read_text().replace("    color: [1, 0.5, 0]", "    colr: [1, 0.5, 0]"))
    _update_until(window, lambda: "did not load" in window.err.getvalue())
    shown = window.errors.text
    assert "colr" in shown
    window.builds.run_pending()
    live_builds.take_build(window)
    assert window.scene.shapes() == Live(steps=1).apply(first).shapes()  # drawn
    assert window.errors.text == shown  # and the broken file's error still said
