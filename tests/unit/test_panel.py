"""The window's panel (app.panel) against `eggscene explain`'s text, and the picked point
explained again alone (cpu.explain.explain_kept) against a fresh explanation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.app.controllers import SceneControls, live_scene
from eggscene.app.panel import panel_lines, window_point
from eggscene.commands.explain import to_text
from eggscene.config.loader import load_scene
from eggscene.cpu.explain import explain, explain_kept, pick, vector
from eggscene.cpu.formula import TERMS, UNLIT

ROOT = Path(__file__).resolve().parents[2]
SIZE = (200, 200)
PIXEL = (100, 75)  # on the egg, top-left origin


@pytest.fixture(scope="module")
def scene():
    return load_scene(ROOT / "scenes" / "two_lights.yaml")


def test_the_panel_prints_explains_numbers(scene):
    (e,) = explain(scene, [PIXEL], SIZE)
    text = to_text(e, scene, 0.0, None)
    panel = "\n".join(panel_lines(e, scene))
    for part in e.sample.lights:
        for term in (part.ambient, part.diffuse, part.specular, part.to_light):
            assert vector(term) in text and vector(term) in panel
    for v in (e.sample.point, e.sample.normal, e.sample.view, e.sample.unclamped):
        assert vector(v) in text and vector(v) in panel
    assert str(tuple(e.rgb8.tolist())) in text and str(tuple(e.rgb8.tolist())) in panel
    assert panel_lines(explain(scene, [(0, 0)], SIZE)[0], scene) == [], "background: none"


def test_the_panel_has_every_term_of_each_light():
    scene = load_scene(ROOT / "scenes" / "three_light_types.yaml")
    (e,) = explain(scene, [PIXEL], SIZE)
    assert e.object == "egg"
    lines = panel_lines(e, scene)
    for part in e.sample.lights:
        start = next(i for i, line in enumerate(lines)
                     if line.startswith(f"{part.light.name} ({part.light.type}): "))  # fmt: skip
        block = "\n".join(lines[start : start + 4])
        assert "diffuse = " in lines[start + 2]  # where the window's test reads it
        for t in TERMS:
            shown = f"{t.symbol_for(scene.lighting.model)} = " in block
            assert shown == t.applies(part.light), (part.light.name, t.name)
    assert "d = inf" in "\n".join(lines), "the directional light is at infinity"
    for t in UNLIT:
        assert f"{t.symbol} = {vector(getattr(e.sample, t.name))}" in "\n".join(lines)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_the_kept_point_after_a_light_moves_equals_a_fresh_explanation(scene, shading):
    controls = SceneControls.from_scene(
        load_scene(ROOT / "scenes" / "two_lights.yaml", [f"lighting.shading={shading}"])
    )
    _, kept = pick(live_scene(controls), PIXEL, SIZE)
    controls.lights["blue"].drag(40, 15)  # the blue light moves; the camera stays
    moved = live_scene(controls)
    again = explain_kept(moved, kept)
    (fresh,) = explain(moved, [PIXEL], SIZE)
    assert again.object == fresh.object == "egg"
    for a, b in zip(again.sample.lights, fresh.sample.lights, strict=True):
        for name in ("to_light", "n_dot_l", "s", "ambient", "diffuse", "specular"):
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12,
                                       atol=1e-15)  # fmt: skip
    np.testing.assert_allclose(again.color, fresh.color, rtol=1e-12, atol=1e-15)
    assert panel_lines(again, moved) == panel_lines(fresh, moved)


def test_the_live_scene_is_what_the_window_draws(scene):
    controls = SceneControls.from_scene(scene)
    controls.lights["yellow"].drag(-30, 10)
    controls.camera.drag(25, -5)
    live = live_scene(controls)
    np.testing.assert_array_equal(live.camera.view_matrix(), controls.camera.view_matrix())
    yellow = next(light for light in live.lights if light.name == "yellow")
    np.testing.assert_allclose(yellow.world_position(), controls.light_positions()["yellow"],
                               rtol=1e-15)  # fmt: skip


def test_window_point_projects_and_refuses_points_behind_the_eye(scene):
    view, projection = scene.camera.view_matrix(), scene.camera.projection_matrix(1.0)
    x, y = window_point(np.array(scene.camera.target), view, projection, (800, 600))
    assert (x, y) == pytest.approx((400, 300))
    behind = 2 * np.array(scene.camera.eye) - np.array(scene.camera.target)
    assert window_point(behind, view, projection, (800, 600)) is None
