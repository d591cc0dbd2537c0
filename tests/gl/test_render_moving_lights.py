"""A moving light (`orbit.speed`) drawn at `--time t` is the picture of the light set at the
moved angles with `--set`: pixel-equal, on the GPU and against the CPU reference."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from eggscene import cli
from eggscene.config.loader import load_scene
from eggscene.cpu import reference
from eggscene.gl import headless

SCENE = str(Path(__file__).parents[2] / "scenes" / "two_lights.yaml")
SPEED = ["--set", "lights.blue.orbit.speed={azimuth: 30, elevation: 20}",
         "--set", "lights.yellow.orbit.speed={azimuth: -40}", "--size", "64x64"]  # fmt: skip
# At t = 1.5: blue 45 + 45 = 90, 20 + 30 = 50; yellow 200 - 60 = 140.
MOVED = ["--set", "lights.blue.orbit.azimuth=90", "--set", "lights.blue.orbit.elevation=50",
         "--set", "lights.yellow.orbit.azimuth=140", "--size", "64x64"]  # fmt: skip


def _render(tmp_path: Path, name: str, *args: str) -> np.ndarray:
    out = tmp_path / name
    assert cli.main(["render", SCENE, "-o", str(out), *args]) == 0
    return np.asarray(Image.open(out))


def test_render_at_time_t_is_the_light_set_at_the_moved_angles(tmp_path):
    moving = _render(tmp_path, "moving.png", *SPEED, "--time", "1.5")
    moved = _render(tmp_path, "moved.png", *MOVED)
    still = _render(tmp_path, "still.png", *SPEED)
    assert np.array_equal(moving, moved)
    assert not np.array_equal(moving, still)  # the lights did move


def test_the_reference_places_the_moving_light_where_the_gpu_does():
    scene = load_scene(SCENE, overrides=[s for s in SPEED[:4] if s != "--set"])
    gpu = headless.render_float(scene, size=(64, 64), time=1.5, clamp=True)
    cpu = reference.render(scene, size=(64, 64), time=1.5)
    still = reference.render(scene, size=(64, 64), time=0.0)
    _, interior = reference.coverage_mask(scene, (64, 64), time=1.5)
    assert interior.sum() > 50
    assert np.abs(gpu - cpu)[interior].max() < 2 / 255
    assert np.abs(gpu - still)[interior].max() > 20 / 255  # where the light was at t = 0
