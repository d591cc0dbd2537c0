"""docs/gallery/: the four seed scenes as `eggscene render` draws them, re-rendered and
compared with the committed pictures.

Regenerate with `eggscene render scenes/NAME.yaml -o docs/gallery/NAME.png` after a change
that is meant to change the pictures.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene.config.loader import load_scene
from eggscene.gl import headless

ROOT = Path(__file__).resolve().parents[2]
# picture -> (the exercise's figure it reproduces, scene file, --set overrides)
MOVED = (
    "lights.blue.orbit.azimuth=140",
    "lights.blue.orbit.elevation=50",
    "lights.yellow.orbit.azimuth=330",
    "lights.yellow.orbit.elevation=10",
)
GALLERY = {
    "teapot": ("Fig. 1", "teapot", ()),
    "egg_no_normals": ("Fig. 3", "egg_no_normals", ()),
    "egg_yellow": ("Fig. 4", "egg_yellow", ()),
    "two_lights": ("Fig. 6", "two_lights", ()),
    "two_lights_moved": ("Fig. 7", "two_lights", MOVED),
    "egg_parametric": ("Fig. 4, the egg as formulas", "egg_parametric", ()),
    "egg_given_normals": ("the exercise's N by hand", "egg_given_normals", ()),
    "torus": ("a parametric torus", "torus", ()),
    "three_light_types": ("point, directional and spot lights", "three_light_types", ()),
}


@pytest.mark.parametrize("name", sorted(GALLERY))
def test_gallery_picture_is_what_the_renderer_draws(gl_context, name):
    expected = np.asarray(Image.open(ROOT / "docs" / "gallery" / f"{name}.png").convert("RGB"))
    _, scene_name, overrides = GALLERY[name]
    scene = load_scene(ROOT / "scenes" / f"{scene_name}.yaml", overrides=overrides)
    got = headless.render(scene)
    assert got.shape == expected.shape
    difference = np.abs(got.astype(np.int16) - expected.astype(np.int16)).max(axis=2)
    # Judged over the object, not the black background that would dilute a drift: other
    # drivers rasterise silhouettes and round a little differently, so a few levels
    # everywhere and a few edge pixels more, nothing else.
    drawn = (expected.sum(axis=2) > 0) | (got.sum(axis=2) > 0)
    assert drawn.mean() > 0.05, "the object is drawn and lit"
    on_object = difference[drawn]
    assert on_object.mean() < 0.5, f"mean difference {on_object.mean():.3f} levels on the object"
    assert (on_object > 4).mean() < 0.01, f"{(on_object > 4).sum()} object pixels off by > 4"


# side-by-side pictures: name -> (scene file, size, the right side's --compare overrides)
COMPARED = {
    "teapot_linear_srgb": ("teapot", (400, 400), ("output.encoding=srgb",)),
}


@pytest.mark.parametrize("name", sorted(COMPARED))
def test_compared_gallery_picture_is_both_sides_as_rendered(gl_context, name):
    expected = np.asarray(Image.open(ROOT / "docs" / "gallery" / f"{name}.png").convert("RGB"))
    scene_name, (width, height), compare = COMPARED[name]
    size = (f"window.size=[{width}, {height}]",)
    path = ROOT / "scenes" / f"{scene_name}.yaml"
    left = headless.render(load_scene(path, overrides=size))
    right = headless.render(load_scene(path, overrides=(*size, *compare)))
    assert expected.shape == (height, 2 * width, 3)
    for half, got in ((expected[:, :width], left), (expected[:, width:], right)):
        difference = np.abs(got.astype(np.int16) - half.astype(np.int16)).max(axis=2)
        drawn = (half.sum(axis=2) > 0) | (got.sum(axis=2) > 0)
        assert drawn.mean() > 0.05
        assert difference[drawn].mean() < 0.5 and (difference[drawn] > 4).mean() < 0.01
    assert not np.array_equal(expected[:, :width], expected[:, width:])  # srgb differs
