"""The two programs a scene can get: the plain one, without caps or scaled distances, for
values that cannot leave float32 (colours, positions and far planes up to 1e12), and the
WIDE_RANGE one, which caps every product and scales every light distance. They must draw the
same picture wherever both apply, neither may give NaN at its own limits, and a frame whose
lights and the points it lights (its objects' boxes: vertices and centroids are lit in view
or not) are more than 1e18 apart must be drawn with the wide one whatever the scene said.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from eggscene.gl import headless
from eggscene.scene import (
    Attenuation,
    Camera,
    Egg,
    Light,
    Lighting,
    Material,
    Node,
    Parametric,
    Scene,
)
from eggscene.shading import program
from eggscene.shading.program import LIGHT_DISTANCE_LIMIT, RANGE_LIMIT

Renderer = pytest.importorskip(
    "eggscene.gl.renderer", reason="pyglet's OpenGL (EGL) cannot be loaded here"
).Renderer

ROOT = Path(__file__).resolve().parents[2]
SIZE = (96, 96)
EGG = Egg(32)


@pytest.fixture(scope="module")
def float_target(gl_context: None) -> headless.Offscreen:
    with headless.Offscreen(SIZE, float_target=True) as target:
        yield target


def draw(target: headless.Offscreen, scene: Scene, wide: bool, **options: object) -> tuple:
    """(image (H, W, 3) float32 unclamped, the key drawn with) of `scene`, with the scene's
    own range decision replaced by `wide`."""
    renderer = Renderer(scene, clamp_output=False, wide=wide)
    try:
        target.draw(renderer, **options)
        return target.read(), renderer.drawn_key
    finally:
        renderer.delete()


CASES = [("two_lights", "phong"), ("two_lights", "gouraud"), ("two_lights", "flat"),
         ("teapot", "phong"), ("three_light_types", "phong"), ("torus", "phong"),
         ("egg_yellow", "gouraud")]  # fmt: skip


@pytest.mark.parametrize(("name", "shading"), CASES)
def test_the_plain_and_the_wide_program_draw_the_same(float_target, name, shading):
    scene = load_scene(ROOT / "scenes" / f"{name}.yaml")
    scene = replace(scene, lighting=replace(scene.lighting, shading=shading))
    plain, plain_key = draw(float_target, scene, wide=False)
    wide, wide_key = draw(float_target, scene, wide=True)
    assert not plain_key.wide_range and wide_key.wide_range
    assert np.isfinite(plain).all() and np.isfinite(wide).all()
    # The same formula, summed in another order (att * (N.L kd Id + S^n ks Is) against
    # (kd att N.L) Id + (ks att S^n) Is) and with the distance by inversesqrt instead of
    # scaled: float32 rounding, relative to the pixel's value or to 1 (white) below it. A
    # few ulps (2^-24) of R.V or N.H grow n times in S^n: measured 1.7e-6 to 8.1e-6
    # (the torus, n = 40) against a bound of 8 (1 + n) ulps, 1.2e-5 to 2.0e-5.
    scale = np.maximum(np.abs(wide), 1.0)
    n = max(item.node.material.shininess for item in scene.draw_items())
    assert (np.abs(plain - wide) / scale).max() < 8 * (1 + n) * 2.0**-24
    as_bytes = [np.round(np.clip(x, 0, 1) * 255) for x in (plain, wide)]
    assert np.abs(as_bytes[0] - as_bytes[1]).max() <= 1


def at_the_limit(**lighting: object) -> Scene:
    """Every colour at RANGE_LIMIT, a light on the egg's surface with constant attenuation 0
    (att = 1e6 there) and another 1e12 away: the plain program's
    extremes."""
    big = (RANGE_LIMIT,) * 3
    material = Material(ambient=big, diffuse=big, specular=big, emission=big,
                        shininess=lighting.pop("shininess", 20.0))  # fmt: skip
    on_surface = Light("on", ambient=big, diffuse=big, specular=big, position=(0.0, 10.0, 0.0),
                       attenuation=Attenuation(0.0, 1.0, 1.0))  # fmt: skip
    distant = Light("far", ambient=big, diffuse=big, specular=big,
                    position=(0.0, 0.0, RANGE_LIMIT * 0.99))  # fmt: skip
    return Scene(
        title="limit",
        camera=Camera(eye=(0.0, 5.0, 14.0), target=(0.0, 5.0, 0.0), near=1e-3, far=100.0),
        lighting=Lighting(global_ambient=big, **lighting),
        objects=(Node("egg", shape=EGG, material=material),),
        lights=(on_surface, distant),
    )


@pytest.mark.parametrize(
    "lighting",
    [{}, {"shininess": 0.0}, {"shininess": 1e30}, {"model": "blinn"}, {"shading": "gouraud"},
     {"shading": "flat"}, {"attenuate_ambient": True}],  # fmt: skip
    ids=repr,
)
def test_the_plain_program_gives_no_nan_at_its_limits(float_target, lighting):
    scene = at_the_limit(**lighting)
    assert not program.ProgramKey.for_scene(scene).wide_range  # the plain program's own
    image, key = draw(float_target, scene, wide=False)
    assert not key.wide_range
    assert np.isfinite(image).all() and (image >= 0).all()
    lit = (image > 0).any(axis=2)
    assert lit.sum() > 1000
    # Nothing overflowed, so the wide program's caps never acted: the same values.
    wide, _ = draw(float_target, scene, wide=True)
    assert (np.abs(image - wide)[lit] / wide[lit].max(axis=-1, keepdims=True)).max() < 1e-5


def test_a_frame_beyond_the_distance_limit_draws_with_the_wide_program(float_target):
    light = Light("l", position=(0.0, 10.0, 30.0), attenuation=Attenuation(1.0, 0.0, 0.0))
    scene = Scene(title="near", camera=Camera(eye=(0.0, 5.0, 30.0), target=(0.0, 5.0, 0.0)),
                  objects=(Node("egg", shape=EGG),), lights=(light,))  # fmt: skip
    renderer = Renderer(scene, clamp_output=False)
    try:
        assert not renderer.key.wide_range
        float_target.draw(renderer)
        near = float_target.read()
        assert not renderer.drawn_key.wide_range
        # The light dragged 2e19 above: its squared distance, 4e38, passes float32, so the
        # plain program would light nothing but its ambient term. The wide one lights the egg
        # as a light that far does without attenuation: as a directional light from above.
        beyond = (0.0, LIGHT_DISTANCE_LIMIT * 20, 0.0)
        float_target.draw(renderer, light_positions={"l": beyond})
        far = float_target.read()
        assert renderer.drawn_key.wide_range
        sun = Light("l", type="directional", position=None, direction=(0.0, -1.0, 0.0))
        directional = Renderer(replace(scene, lights=(sun,)), clamp_output=False)
        float_target.draw(directional)
        expected = float_target.read()
        directional.delete()
        assert (expected > 0.05).any(axis=2).sum() > 100  # the egg's upper part, lit
        np.testing.assert_allclose(far, expected, rtol=1e-5, atol=1e-6)
        # and back: the plain program again, and the first picture
        float_target.draw(renderer)
        assert not renderer.drawn_key.wide_range
        assert np.array_equal(float_target.read(), near)
        assert renderer.program_count == 2
    finally:
        renderer.delete()


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_vertices_far_outside_the_view_make_the_frame_wide(float_target, shading, monkeypatch):
    # Gouraud lights every vertex and flat every triangle's centroid, in view or not: a floor
    # scaled 1e20 puts them 1e20 from the light, beyond what the plain program's squared
    # distance holds, though every fragment is near. The renderer sees it from the objects'
    # boxes (a review found the plain program's white 255 where the floor is black).
    floor = Parametric(x="2*u-1", y="0", z="2*v-1", grid=(1, 1), normal=("0", "1", "0"))
    light = Light("l", position=(0.0, 20.0, 0.0), ambient=(1.0, 1.0, 1.0),
                  attenuation=Attenuation(1.0, 0.1, 0.0))  # fmt: skip
    scene = Scene(
        title="floor",
        camera=Camera(eye=(0.0, 10.0, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0),
                      near=0.1, far=1000.0),  # fmt: skip
        lighting=Lighting(shading=shading, attenuate_ambient=True),
        objects=(Node("floor", shape=floor, material=Material(ambient=(0.5,) * 3),
                      scale=(1e20, 1e20, 1e20)),),  # fmt: skip
        lights=(light,),
    )
    assert not program.ProgramKey.for_scene(scene).wide_range  # the scene's values are small
    image, key = draw(float_target, scene, wide=False)
    assert key.wide_range
    assert np.isfinite(image).all()
    wide, _ = draw(float_target, scene, wide=True)
    np.testing.assert_array_equal(image, wide)
    # Not vacuous: without the boxes' check the frame keeps the plain program, whose
    # distances there pass float32 (taken as its largest, and L as 0: no NaN, but not the
    # formula's values either; the floor is all but black in both).
    from eggscene.gl import renderer as renderer_module

    monkeypatch.setattr(renderer_module, "LIGHT_DISTANCE_LIMIT", math.inf)
    plain, plain_key = draw(float_target, scene, wide=False)
    assert not plain_key.wide_range and np.isfinite(plain).all()
    assert not np.allclose(plain, wide, rtol=1e-3, atol=0.0)


@pytest.mark.parametrize(("near", "far"), [(1e3, 5e18), (1.0, 1e19)])
def test_a_far_plane_alone_does_not_widen_a_frame(float_target, near, far):
    # The points a frame lights lie in its objects' boxes (and, per fragment, inside the
    # view): a far plane past the limit with the egg near keeps every distance small.
    scene = replace(load_scene(ROOT / "scenes" / "two_lights.yaml"), camera=Camera())
    renderer = Renderer(scene, clamp_output=False)
    try:
        camera = Camera(eye=(0.0, 5.0, 1e4), target=(0.0, 5.0, 0.0), near=near, far=far)
        width, height = SIZE
        matrices = (camera.view_matrix(), camera.projection_matrix(width / height))
        float_target.draw(renderer, camera=matrices)
        assert not renderer.drawn_key.wide_range
        assert np.isfinite(float_target.read()).all()
    finally:
        renderer.delete()
