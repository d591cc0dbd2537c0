"""The renderer's per-frame caches never show a stale frame: one Renderer drawing a spinning
scene at several times, with a moving light, a changing camera and a changing polygon mode,
gives exactly what a fresh Renderer draws for each frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene import load_scene, load_scene_text
from eggscene.geometry import transform
from eggscene.gl.headless import Offscreen
from eggscene.gl.renderer import Renderer

ROOT = Path(__file__).resolve().parents[2]
SIZE = (96, 80)


def frame(renderer: Renderer, target: Offscreen, **options: object) -> np.ndarray:
    target.draw(renderer, **options)
    return target.read().copy()


def fresh(scene, target: Offscreen, **options: object) -> np.ndarray:
    r = Renderer(scene)
    try:
        return frame(r, target, **options)
    finally:
        r.delete()


def test_one_renderer_draws_every_frame_as_a_fresh_one_does(gl_context):
    text = (ROOT / "scenes" / "egg_yellow.yaml").read_text()
    moving = "orbit: {radius: 10, azimuth: 30, elevation: 20, speed: {azimuth: 90}}"
    scene = load_scene_text(text.replace("position: [6, 6, 10]", moving))
    assert scene.lights[0].orbit is not None and scene.objects[0].spin is not None  # fmt: skip
    far = transform.look_at((0.0, 6.0, 24.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    camera = (far, scene.camera.projection_matrix(SIZE[0] / SIZE[1]))
    frames = [
        {"time": 0.0},
        {"time": 0.5},  # the egg spins and the light moves
        {"time": 0.5},  # the same frame again, from the caches
        {"time": 0.5, "camera": camera},  # another camera
        {"time": 0.5},  # and back
        {"time": 0.5, "polygon_mode": "line"},
        {"time": 0.0},  # back in time
        {"time": 0.0, "light_positions": {scene.lights[0].name: np.array([0.0, 0.0, 12.0])}},
        {"time": 0.0},  # the light let go
    ]
    with Offscreen(SIZE) as target:
        shared = Renderer(scene)
        try:
            drawn = [frame(shared, target, **f) for f in frames]
        finally:
            shared.delete()
        for f, image in zip(frames, drawn, strict=True):
            assert np.array_equal(image, fresh(scene, target, **f)), f
    assert not np.array_equal(drawn[0], drawn[1]), "the scene moved between t = 0 and 0.5"
    assert not np.array_equal(drawn[2], drawn[3]), "the camera moved"
    assert not np.array_equal(drawn[6], drawn[7]), "the light moved"


@pytest.mark.parametrize("time", [0.25, 1.0])
def test_a_new_scene_is_drawn_afresh(gl_context, time):
    a = load_scene(ROOT / "scenes" / "egg_yellow.yaml")
    red = ["materials.white_shiny.diffuse=[1, 0, 0]"]
    b = load_scene(ROOT / "scenes" / "egg_yellow.yaml", overrides=red)
    with Offscreen(SIZE) as target:
        shared = Renderer(a)
        try:
            frame(shared, target, time=time)
            shared.set_scene(b)
            image = frame(shared, target, time=time)
        finally:
            shared.delete()
        assert np.array_equal(image, fresh(b, target, time=time))
