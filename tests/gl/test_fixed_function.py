"""The original's look: the `fixed-function` preset against real OpenGL 1.x lighting.

Fixed-function OpenGL (a compatibility context, drawn in a subprocess by `fixed_function`)
lights the same meshes as the CPU reference and the GPU renderer. With the preset, all three
must agree to a couple of levels of 255 on interior pixels (away from silhouettes, where
coverage rules differ). Run with ``pytest -s`` to see the measured errors.
"""

from __future__ import annotations

import dataclasses
import importlib.util
from pathlib import Path

import numpy as np
import pytest
from fixed_function import FixedFunctionUnavailable, pack_scene, render_fixed_function

from eggscene.config.loader import load_scene, load_scene_text
from eggscene.cpu import reference
from eggscene.scene import Lighting, Material, Scene, Window

SCENES = Path(__file__).resolve().parents[2] / "scenes"
SIZE = (96, 96)
# Levels of 255 over interior pixels: float32 GPUs against float64, plus 8-bit rounding.
MEAN_LIMIT, MAX_LIMIT = 0.5, 2.0

HAVE_TEAPOT = importlib.util.find_spec("eggscene.geometry.teapot") is not None
needs_teapot = pytest.mark.skipif(
    not HAVE_TEAPOT, reason="eggscene.geometry.teapot not written yet"
)


def fixed_function_lighting() -> Lighting:
    """The loader's own mapping of the preset, so the test follows SCENE_FORMAT.md's loader."""
    return load_scene_text("lighting: {preset: fixed-function}\nlights: []").lighting


def preset_scene(name: str) -> Scene:
    """A seed scene with its lighting replaced by the fixed-function preset."""
    scene = load_scene(SCENES / f"{name}.yaml")
    return dataclasses.replace(scene, lighting=fixed_function_lighting())


def interior_error(a: np.ndarray, b: np.ndarray, interior: np.ndarray) -> tuple[float, float]:
    """(mean, max) absolute difference in levels of 255 over `interior` pixels, all channels."""
    diff = np.abs(np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64))[interior]
    return float(diff.mean()), float(diff.max())


def report(label: str, mean: float, worst: float, pixels: int) -> None:
    print(f"\n  {label:<44} interior {pixels:5d} px   mean {mean:6.3f}   max {worst:6.3f}")


@pytest.fixture(scope="module")
def fixed_function_gl():
    """Skip the module's GL tests, with the reason, where no compatibility context exists."""
    try:
        render_fixed_function(Scene("probe", lighting=fixed_function_lighting()), (8, 8))
    except FixedFunctionUnavailable as error:
        pytest.skip(f"no OpenGL compatibility context for fixed-function lighting: {error}")


@pytest.fixture(scope="module")
def gpu(gl_context):
    """`eggscene.gl.headless`, in the shared headless context (conftest skips without one)."""
    from eggscene.gl import headless

    return headless


# --- the harness itself ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "change, complaint",
    [
        ({"model": "phong"}, "model 'phong'"),
        ({"shading": "phong"}, "shading 'phong'"),
        ({"shading": "flat"}, "shading 'flat'"),
    ],
)
def test_harness_refuses_lighting_opengl_1_cannot_compute(change, complaint):
    scene = dataclasses.replace(
        preset_scene("egg_yellow"),
        lighting=dataclasses.replace(fixed_function_lighting(), **change),
    )
    with pytest.raises(ValueError, match=complaint):
        pack_scene(scene, SIZE)


def test_harness_refuses_shininess_above_128():
    scene = preset_scene("egg_yellow")
    lighting = dataclasses.replace(scene.lighting, shininess_limit=None)
    shiny = dataclasses.replace(scene.objects[0].children[0], material=Material(shininess=200))
    spinner = dataclasses.replace(scene.objects[0], children=(shiny,))
    with pytest.raises(ValueError, match="shininess 200"):
        pack_scene(dataclasses.replace(scene, lighting=lighting, objects=(spinner,)), SIZE)


def test_harness_draws_the_background_where_nothing_is(fixed_function_gl):
    scene = Scene(
        "empty", window=Window(background=(1, 0.5, 0)), lighting=fixed_function_lighting()
    )
    image = render_fixed_function(scene, (8, 4))
    assert image.shape == (4, 8, 3) and image.dtype == np.uint8
    np.testing.assert_array_equal(image, np.broadcast_to([255, 128, 0], (4, 8, 3)))


# --- fixed-function against the CPU reference ----------------------------------------------

FF_SCENES = [
    pytest.param("teapot", marks=needs_teapot),
    "egg_yellow",
    "egg_no_normals",
    "two_lights",
]


@pytest.mark.parametrize("name", FF_SCENES)
def test_fixed_function_matches_the_reference(fixed_function_gl, name):
    scene = preset_scene(name)
    old = render_fixed_function(scene, SIZE)
    frame = reference.render_frame(scene, SIZE)
    mean, worst = interior_error(old, frame.color * 255, frame.interior)
    report(f"fixed-function vs CPU reference: {name}", mean, worst, int(frame.interior.sum()))
    assert frame.interior.sum() > 300
    # Coverage agrees except on a thin rim of silhouette pixels.
    assert np.mean((old.sum(axis=2) > 0) != frame.covered) < 0.01
    assert mean <= MEAN_LIMIT and worst <= MAX_LIMIT


# --- the GPU renderer's preset against fixed-function ---------------------------------------


@pytest.mark.parametrize("name", FF_SCENES)
def test_preset_on_the_gpu_matches_fixed_function(fixed_function_gl, gpu, name):
    scene = preset_scene(name)
    old = render_fixed_function(scene, SIZE)
    new = gpu.render(scene, SIZE)
    interior = reference.render_frame(scene, SIZE).interior
    mean, worst = interior_error(new, old, interior)
    report(f"GPU preset vs fixed-function: {name}", mean, worst, int(interior.sum()))
    assert interior.sum() > 300
    assert mean <= MEAN_LIMIT and worst <= MAX_LIMIT


@needs_teapot
def test_preset_comparison_can_fail(fixed_function_gl, gpu):
    # The exercise's own teapot.yaml (phong model, per-fragment shading) is visibly not what
    # OpenGL 1.x drew: the comparison above must be able to tell.
    scene = load_scene(SCENES / "teapot.yaml")
    old = render_fixed_function(preset_scene("teapot"), SIZE)
    new = gpu.render(scene, SIZE)
    interior = reference.render_frame(scene, SIZE).interior
    assert interior_error(new, old, interior)[1] > 10 * MAX_LIMIT
