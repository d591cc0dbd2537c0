"""The exported page in a real browser: Debian's Chromium, headless, WebGL2 on SwiftShader,
driven by Playwright (`tools.web_browser`); one browser for the module.

It draws what `eggscene render` draws (every shipped scene and each option's case, on the
pixels rasterisers agree on), a drag moves the bound light to angles that `render --set`
draws the same, `?pick=` gives `eggscene explain --json`'s numbers, and nothing is fetched.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

import eggscene
from eggscene.commands.common import strict_json
from eggscene.commands.explain import to_json
from eggscene.cpu import reference
from eggscene.cpu.explain import explain
from eggscene.web import agreement
from eggscene.web.adapter import load
from eggscene.web.page import page_html
from tools import web_browser

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
SIZE = 160  # pixels a side: small, so SwiftShader and the CPU reference stay quick
TIME = 1.5  # s: the spinning scenes have turned
SCREENSHOT = ROOT / "docs" / "web_page.png"


@pytest.fixture(scope="module")
def browser(gl_context):
    try:
        with web_browser.chromium() as b:
            yield b
    except web_browser.BrowserUnavailable as error:
        pytest.skip(str(error))


def export(tmp_path: Path, name: str, sets: tuple[str, ...] = (), size: int = SIZE):
    scene = load(SCENES / f"{name}.yaml", (f"window.size=[{size}, {size}]", *sets))
    path = tmp_path / f"{name}.html"
    path.write_text(page_html(scene), encoding="utf-8")
    return scene, path


@pytest.fixture
def opened(browser):
    pages = []

    def open_(address: str, size=(SIZE, SIZE), scale: float = 1.0):
        pages.append(web_browser.open_page(browser, address, size, scale))
        return pages[-1]

    yield open_
    for page in pages:
        page.page.context.close()


@pytest.mark.parametrize("case", list(agreement.CASES))
def test_the_page_draws_what_render_draws(tmp_path, opened, case):
    name, sets = agreement.CASES[case]
    scene, path = export(tmp_path, name, sets)
    page = opened(web_browser.url(path, hud=0, t=TIME))
    assert page.state()["errors"] == []
    shown = page.pixels()
    mask = agreement.compared(scene, time=TIME, subpixel_bits=page.subpixel_bits())
    a = agreement.agreement(shown, eggscene.render(scene, time=TIME), mask)
    print(f"\n{case}: {a}")
    assert a.pixels > 500, f"{case}: only {a.pixels} pixels compared"
    assert a.met, a


@pytest.mark.parametrize("case", ["teapot", "shininess 0"])
def test_the_reference_on_the_page_s_vertex_grid_draws_the_page(tmp_path, opened, case):
    """Why `agreement.snap_sensitive` leaves pixels out: the pages that once missed "none
    over 3" (the teapot's spout at 160 x 160, shininess 0's terminator) are the CPU
    reference with its vertices on the page's 1/2^SUBPIXEL_BITS grid, and `render` is the
    exact reference, on every interior pixel."""
    name, sets = agreement.CASES[case]
    scene, path = export(tmp_path, name, sets)
    page = opened(web_browser.url(path, hud=0, t=TIME))
    bits = page.subpixel_bits()
    drawn = reference.draw(scene, time=TIME, subpixel_bits=bits)
    snapped = np.round(reference.render_frame(scene, time=TIME, drawn=drawn).color * 255)
    exact = reference.render_frame(scene, time=TIME)
    interior = agreement.compared(scene, time=TIME)  # without the snap-sensitive pixels' cut
    on_grid = agreement.agreement(page.pixels(), snapped.astype(np.uint8), interior)
    assert on_grid.worst <= 1, on_grid
    assert agreement.agreement(eggscene.render(scene, time=TIME),
                               np.round(exact.color * 255).astype(np.uint8), interior).worst <= 1
    # not vacuous: the grid moves pixels, and the page with them
    assert agreement.agreement(page.pixels(), eggscene.render(scene, time=TIME), interior).worst > 3


def test_a_drag_moves_the_bound_light_and_render_set_draws_the_same(tmp_path, opened):
    scene, path = export(tmp_path, "two_lights")
    page = opened(web_browser.url(path, hud=0))
    before = page.state()["lights"]
    frame = page.frame()
    box = page.page.locator("#scene").bounding_box()
    mouse = page.page.mouse
    mouse.move(box["x"] + 80, box["y"] + 80)
    mouse.down(button="left")
    for step in range(1, 11):
        mouse.move(box["x"] + 80 + 4 * step, box["y"] + 80 - 2 * step)
    mouse.up(button="left")
    page.wait_frame(frame)
    page.page.wait_for_timeout(100)  # the last motion's frame
    page.wait_frame(page.frame() - 1)
    after = page.state()["lights"]
    assert after["yellow"] == before["yellow"]  # the right button's light stays
    blue = after["blue"]
    # 40 px right and 20 px up at 0.5 degrees a pixel, each sign as the light follows
    assert abs(blue["azimuth"] - before["blue"]["azimuth"]) == pytest.approx(20.0)
    assert abs(blue["elevation"] - before["blue"]["elevation"]) == pytest.approx(10.0)
    moved = load(SCENES / "two_lights.yaml", (
        f"window.size=[{SIZE}, {SIZE}]", f"lights.blue.orbit.azimuth={blue['azimuth']!r}",
        f"lights.blue.orbit.elevation={blue['elevation']!r}"))
    bits = page.subpixel_bits()
    a = agreement.agreement(page.pixels(), eggscene.render(moved),
                            agreement.compared(moved, subpixel_bits=bits))
    assert a.met, a
    # not vacuous: the file's picture differs from the dragged one
    unmoved = agreement.agreement(page.pixels(), eggscene.render(scene), agreement.compared(moved))
    assert unmoved.over_3 > 100


def _numbers_agree(expected, got, where=""):
    """Every key of `explain --json` but the GPU's pixel, numbers to 1e-4."""
    if isinstance(expected, dict):
        assert set(got) == set(expected), where
        for key, value in expected.items():
            if key not in ("gpu_rgb8", "difference"):
                _numbers_agree(value, got[key], f"{where}.{key}")
    elif isinstance(expected, list):
        assert len(got) == len(expected), where
        for i, (e, g) in enumerate(zip(expected, got, strict=True)):
            _numbers_agree(e, g, f"{where}[{i}]")
    elif isinstance(expected, float) and not isinstance(expected, bool):
        assert got == pytest.approx(expected, abs=1e-4), where
    else:
        assert got == expected, where


@pytest.mark.parametrize("case", ["two_lights", "teapot", "three_light_types", "torus",
                                  "gouraud shading", "flat shading", "blinn model",
                                  "two-sided, inside the egg", "mirrored node",
                                  "srgb output, exposure"])
def test_pick_gives_explain_json_numbers(tmp_path, opened, case):
    name, sets = agreement.CASES[case]
    scene, path = export(tmp_path, name, sets)
    frame = reference.render_frame(scene, time=TIME)
    inside = np.argwhere(frame.interior)
    rim = np.argwhere(frame.covered & ~frame.interior)
    background = np.argwhere(~frame.covered)
    rows = [*inside[[len(inside) // 5, len(inside) // 2, -len(inside) // 5]], rim[len(rim) // 2],
            *background[:1]]  # three interior points, one near a silhouette, the background
    pixels = [(int(x), int(y)) for y, x in rows]
    # as `explain --json` prints them: strict JSON, a number it cannot hold is null
    expected = [strict_json(to_json(e, scene, None)) for e in explain(scene, pixels, None, TIME)]
    assert [e["interior"] for e in expected[:4]] == [True, True, True, False]
    for (x, y), want in zip(pixels, expected, strict=True):
        page = opened(web_browser.url(path, hud=0, t=TIME, pick=f"{x},{y}"))
        got = json.loads(page.page.inner_text("#explain-json"))
        assert len(got) == 1
        _numbers_agree(want, got[0])
        if want.get("interior") and want["edge_distance"] > 0.5:  # its own pixel, beside
            assert max(abs(d) for d in got[0]["difference"]) <= 3


LIGHT_TERMS = ROOT / "tests" / "data" / "light_term" / "correct"


def export_function(tmp_path: Path, glsl: str, sets: tuple[str, ...] = ()):
    """three_light_types (a point, a directional and a spot light) with a correct student's
    light_term, exported as `eggscene export` does: its ES stages compiled by Mesa."""
    from eggscene.gl.program import check_compiles

    scene = load(SCENES / "three_light_types.yaml", (
        f"window.size=[{SIZE}, {SIZE}]", f"lighting.function={LIGHT_TERMS / glsl}", *sets))
    path = tmp_path / "function.html"
    path.write_text(page_html(scene, check_compiles), encoding="utf-8")
    return scene, path


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("glsl", ["reference.glsl", "plain.glsl", "compact.glsl"])
def test_a_function_s_page_draws_what_render_draws(tmp_path, opened, glsl, shading):
    scene, path = export_function(tmp_path, glsl, (f"lighting.shading={shading}",))
    page = opened(web_browser.url(path, hud=0, t=TIME))
    assert page.state()["errors"] == []
    shown = page.pixels()
    a = agreement.agreement(shown, eggscene.render(scene, time=TIME), agreement.compared(
        scene, time=TIME, subpixel_bits=page.subpixel_bits()))
    assert a.pixels > 500 and a.met, a
    # not vacuous: the student's term is what draws (the built-in program's black would not)
    assert shown.max() > 200


def test_a_function_s_explained_pixel_is_explain_json_s(tmp_path, opened):
    scene, path = export_function(tmp_path, "plain.glsl")
    inside = np.argwhere(reference.render_frame(scene, time=TIME).interior)
    y, x = (int(v) for v in inside[len(inside) // 2])
    (want,) = [to_json(e, scene, None) for e in explain(scene, [(x, y)], None, TIME)]
    assert want["function"] == str(LIGHT_TERMS / "plain.glsl")
    want["function"] = "plain.glsl"  # the page names the file, not the exporter's folders
    page = opened(web_browser.url(path, t=TIME, pick=f"{x},{y}"))
    (got,) = json.loads(page.page.inner_text("#explain-json"))
    _numbers_agree(want, got)
    assert max(abs(d) for d in got["difference"]) <= 1
    panel = page.page.inner_text("#panel")
    assert "student's light_term (plain.glsl) on the GPU: (" in panel
    assert "light_term (plain.glsl)" in page.page.inner_text("#hud")


def test_url_set_takes_angles_camera_colours_and_numbers(tmp_path, opened):
    sets = ("lights.yellow.orbit.azimuth=120", "lights.blue.orbit.elevation=-30",
            "camera.eye=[4, 3, 18]", "camera.fov_y=60", "lights.blue.color=[1, 0.5, 0]",
            "materials.white_shiny.shininess=5", "lights.yellow.attenuation.linear=0.01")
    scene, path = export(tmp_path, "two_lights")
    page = opened(web_browser.url(path, sets, hud=0))
    assert page.state()["errors"] == []
    assert page.state()["program"] == "values"
    expected = load(SCENES / "two_lights.yaml", (f"window.size=[{SIZE}, {SIZE}]", *sets))
    a = agreement.agreement(page.pixels(), eggscene.render(expected),
                            agreement.compared(expected, subpixel_bits=page.subpixel_bits()))
    assert a.met, a
    bad = opened(web_browser.url(path, ("lighting.shading=flat", "lights.blue.orbit.radius=-2"),
                                 hud=0))
    errors = bad.state()["errors"]
    assert len(errors) == 2 and "does not take this key" in errors[0] and "radius" in errors[1]
    # ... and the scene is drawn as the file has it
    assert agreement.agreement(bad.pixels(), eggscene.render(scene), agreement.compared(
        scene, subpixel_bits=bad.subpixel_bits())).met


def test_canvas_is_the_window_size_in_device_pixels_and_frames_are_counted(tmp_path, opened):
    _, path = export(tmp_path, "egg_yellow", size=200)
    page = opened(web_browser.url(path), size=(300, 300), scale=2.0)
    canvas = page.page.evaluate("""(() => { const c = document.getElementById('scene');
        const r = c.getBoundingClientRect();
        return [c.width, c.height, r.left, r.top, r.width, r.height,
                getComputedStyle(document.body).margin]; })()""")
    assert canvas == [200, 200, 0, 0, 100, 100, "0px"]
    first = page.frame()
    page.wait_frame(first + 3)  # the spin runs: a frame after each animation step
    page.page.keyboard.press("Space")  # pauses
    page.page.wait_for_timeout(200)
    paused = page.frame()
    page.page.wait_for_timeout(300)
    assert page.frame() <= paused + 1 and page.state()["paused"]


def _pixel_of(scene, world) -> tuple[int, int]:
    """(x, y) image pixel (top-left origin) where `world` (world space) is drawn."""
    w, h = scene.window.size
    clip = scene.camera.projection_matrix(w / h) @ scene.camera.view_matrix() @ np.append(world, 1)
    ndc = clip[:3] / clip[3]
    return int((ndc[0] + 1) * w / 2), int((1 - ndc[1]) * h / 2)


def test_markers_are_the_window_s_3d_shapes_outlined_where_the_egg_hides_them(tmp_path, opened):
    """As gl/overlays.py draws them: a filled shape in the light's colour where it is seen,
    only its edges where the egg is in front (the blue light straight behind it)."""
    sets = ("lights.blue.orbit.azimuth=270", "lights.blue.orbit.elevation=0")
    scene, path = export(tmp_path, "two_lights", sets, size=320)
    lights = {light.name: light for light in scene.lights}
    plain = opened(web_browser.url(path, hud=0), (320, 320)).pixels()  # no HUD, no markers
    shown = opened(web_browser.url(path), (320, 320)).pixels()

    def changed(name: str) -> tuple[int, np.ndarray]:
        x, y = _pixel_of(scene, lights[name].world_position())
        box = np.s_[y - 12:y + 13, x - 12:x + 13]
        return int((np.abs(shown[box].astype(int) - plain[box]).max(axis=2) > 0).sum()), plain[y, x]

    filled, background = changed("yellow")
    outlined, egg = changed("blue")
    assert background.max() == 0 and egg.max() > 0, "yellow before the sky, blue behind the egg"
    assert filled >= 40, filled  # an octahedron 4 % of the view high, filled
    assert 8 <= outlined < filled / 2, (outlined, filled)  # its edges only


def test_the_page_fetches_nothing(tmp_path, opened):
    _, path = export(tmp_path, "teapot")
    page = opened(web_browser.url(path, t=0, pick="80,80"))
    page.page.keyboard.press("h")
    page.page.mouse.wheel(0, -100)
    page.page.wait_for_timeout(200)
    assert page.requests == [page.url]


def test_screenshot_of_the_page_with_hud_markers_and_panel(tmp_path, opened):
    """The README's picture: two_lights at 640 x 640 with its HUD, the lights' markers and a
    picked point's panel. Kept in docs/ when EGGSCENE_WRITE_DOCS=1, else in tmp_path."""
    _, path = export(tmp_path, "two_lights", size=640)
    page = opened(web_browser.url(path, pick="350,250"), size=(640, 640))
    assert page.page.is_visible("#hud") and page.page.is_visible("#panel")
    assert "blue light" in page.page.inner_text("#hud")
    assert "N.L" in page.page.inner_text("#panel")
    target = SCREENSHOT if os.environ.get("EGGSCENE_WRITE_DOCS") == "1" else tmp_path / "p.png"
    page.page.screenshot(path=str(target))
    from PIL import Image

    shot = np.asarray(Image.open(target).convert("RGB"))
    assert shot.shape == (640, 640, 3)
    assert (shot.max(axis=2) > 40).mean() > 0.1  # the egg, the HUD and the panel, not blank


def test_export_refuses_a_broken_scene_and_writes_no_page(tmp_path, capsys):
    from eggscene.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text("title: x\nlights: [{name: a, colr: [1, 1, 1]}]\nobjects: []\n")
    out = tmp_path / "page.html"
    assert main(["export", str(bad), "-o", str(out)]) == 1
    assert f"{bad}:2:20: lights[0].colr: unknown key (did you mean 'color'?)" in \
        capsys.readouterr().err
    assert not out.exists()
    assert main(["export", str(SCENES / "teapot.yaml"), "-o", str(out), "--set",
                 "camera.fov_y=400"]) == 1
    assert "camera.fov_y" in capsys.readouterr().err and not out.exists()
