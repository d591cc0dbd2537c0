"""Offscreen rendering, the float target, the no-NaN cases, and the two commands.

The no-NaN cases draw into an RGBA32F target with the program's final clamp left out
(`clamp_output=False`), because a clamp hides NaN on llvmpipe (its min / max return the
non-NaN operand); `test_the_nan_check_can_fail` shows that an unguarded chunk does put NaN
in those pixels, so the checks are not vacuous.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from conftest import StandIn, uv_sphere
from PIL import Image

from eggscene.config.loader import load_scene
from eggscene.geometry.mesh import Mesh
from eggscene.gl import headless
from eggscene.scene import (
    Attenuation,
    Camera,
    Egg,
    Light,
    Lighting,
    Material,
    Node,
    Orbit,
    Scene,
    Shape,
    Window,
)
from eggscene.shading.assemble import _chunk_file
from eggscene.shading.uploads import FLOAT32_MAX

Renderer = pytest.importorskip(
    "eggscene.gl.renderer", reason="pyglet's OpenGL (EGL) cannot be loaded here"
).Renderer

ROOT = Path(__file__).resolve().parents[2]
SIZE = (48, 48)
SPHERE = StandIn("sphere", 32)
SHINY = Material(ambient=(0.2, 0.2, 0.2), diffuse=(0.7, 0.6, 0.5), specular=(1, 1, 1), shininess=20)
ATTENUATION = Attenuation(1.0, 0.05, 0.001)
SHADINGS = [
    ("phong", "phong"),
    ("phong", "blinn"),
    ("gouraud", "phong"),
    ("gouraud", "blinn"),
    ("flat", "phong"),
]


def scene_of(
    lights: tuple[Light, ...],
    shape: Shape = SPHERE,
    material: Material = SHINY,
    camera: Camera | None = None,
    position: tuple[float, float, float] = (0.0, 0.0, 0.0),
    **lighting: object,
) -> Scene:
    return Scene(
        title="nan",
        window=Window(SIZE, (0.0, 0.0, 0.0)),
        camera=camera or Camera(eye=(0.0, 0.0, 20.0)),
        lighting=Lighting(**lighting),
        objects=(Node("thing", shape=shape, material=material, position=position),),
        lights=lights,
    )


@pytest.fixture(scope="module")
def float_target(gl_context: None) -> headless.Offscreen:
    with headless.Offscreen(SIZE, float_target=True) as target:
        yield target


def draw_float(
    target: headless.Offscreen, scene: Scene, mesh: Mesh | None = None, **renderer: object
) -> np.ndarray:
    """(H, W, 3) float32 as the program wrote it, without the final clamp."""
    meshes = {SPHERE: mesh if mesh is not None else uv_sphere(5.0, 32, 64)}
    r = Renderer(scene, clamp_output=False, meshes=meshes, **renderer)
    try:
        target.draw(r)
        return target.read()
    finally:
        r.delete()


def covered(image: np.ndarray) -> np.ndarray:
    """Pixels the object covers: any channel above the black background (no sum, which
    overflows float32 where the channels are huge)."""
    return (image > 0).any(axis=2)


# ---- render(): shape, orientation, size ------------------------------------------------------


def test_render_returns_rgb_uint8_top_row_first(gl_context):
    # The egg stands on y = 0 with its top at y = 10; seen from (0, 0, 20) it fills the
    # upper half of the picture, so row 0 (the top) must be nearer to it than the last row.
    egg = Egg(16)
    light = Light("l", position=(0.0, 0.0, 20.0))
    image = headless.render(scene_of((light,), shape=egg), size=(40, 30))
    assert image.shape == (30, 40, 3) and image.dtype == np.uint8
    rows = np.nonzero(covered(image).any(axis=1))[0]
    assert rows.max() < 15 and rows.min() > 0  # the upper half only


def test_render_default_size_is_the_window_size(gl_context):
    scene = replace(scene_of((), shape=Egg(8)), window=Window((24, 20), (1.0, 0.0, 0.0)))
    image = headless.render(scene)
    assert image.shape == (20, 24, 3)
    assert np.array_equal(image[0, 0], [255, 0, 0])


BAD_SIZES = [(0, 0), (-5, 10), (20000, 16), (15, 16), (16, 8193), (16.0, 16), (True, 16),
             (16,), (16, 16, 16), "16x16", 16]  # fmt: skip


@pytest.mark.parametrize("render", [headless.render, headless.render_float])
@pytest.mark.parametrize("size", BAD_SIZES, ids=repr)
def test_a_size_outside_the_format_is_a_value_error(render, size):
    # Before any GL: (0, 0) used to read as "framebuffer incomplete" (as if EGL were missing),
    # (-5, 10) and (20000, 16) as a raw GLException.
    scene = scene_of((), shape=Egg(8))
    with pytest.raises(ValueError, match=r"^size must be .* each side 16\.\.8192, got "):
        render(scene, size)
    with pytest.raises(ValueError, match="each side 16..8192"):
        headless.Offscreen(size)


def test_the_size_limits_and_numpy_ints_are_accepted(gl_context):
    scene = scene_of((), shape=Egg(8))
    assert headless.render(scene, (np.int64(16), 17)).shape == (17, 16, 3)
    assert headless.render_float(scene, (16, np.int32(16))).shape == (16, 16, 3)
    assert headless.render(scene, (8192, 16)).shape == (16, 8192, 3)  # the upper limit


@pytest.mark.parametrize("render", [headless.render, headless.render_float])
@pytest.mark.parametrize("time", [float("nan"), float("inf"), -float("inf"), float("1e400"), "1"])
def test_a_time_that_is_not_a_finite_number_is_a_value_error(render, time):
    scene = scene_of((), shape=Egg(8))
    with pytest.raises(ValueError, match="^time must be a finite number of seconds, got "):
        render(scene, (16, 16), time)


def test_render_keeps_only_the_most_recent_framebuffers(gl_context):
    scene = scene_of((), shape=Egg(8))
    sizes = [(16 + i, 16) for i in range(headless.MAX_OFFSCREENS + 2)]
    kept = []
    for size in sizes:
        assert headless.render(scene, size).shape == (16, size[0], 3)
        kept.append(headless._offscreens[(size, False, 0)])
    assert len(headless._offscreens) == headless.MAX_OFFSCREENS
    assert [target.fbo == 0 for target in kept] == [True, True] + [False] * (len(sizes) - 2)
    # Drawing a kept size again reuses its framebuffer and makes it the most recent; an
    # evicted size gets a new one.
    headless.render(scene, sizes[2])
    assert headless._offscreens[(sizes[2], False, 0)] is kept[2]
    headless.render(scene, sizes[0])
    keys = set(headless._offscreens)
    assert (sizes[0], False, 0) in keys and (sizes[3], False, 0) not in keys
    assert kept[3].fbo == 0 and kept[2].fbo != 0


def test_offscreen_reused_for_many_frames(gl_context):
    scene = scene_of((Light("l", position=(0.0, 0.0, 20.0)),), shape=Egg(8))
    with headless.Offscreen((32, 32)) as target:
        frames = []
        for x in (-20.0, 0.0, 20.0):
            target.draw(scene, light_positions={"l": (x, 0.0, 10.0)})
            frames.append(target.read())
    assert not np.array_equal(frames[0], frames[2])
    moved = replace(scene, lights=(Light("l", position=(0.0, 0.0, 10.0)),))
    assert np.array_equal(frames[1], headless.render(moved, (32, 32)))


def test_float_target_keeps_values_above_one(gl_context):
    glowing = replace(SHINY, emission=(2.0, 0.5, 0.0))
    scene = scene_of((), shape=Egg(8), material=glowing)
    image = headless.render_float(scene, SIZE)
    assert image.dtype == np.float32
    lit = image[covered(image)]
    assert np.allclose(lit, [2.0, 0.5, 0.0])  # ke alone: no lights, no global ambient
    clamped = headless.render_float(scene, SIZE, clamp=True)
    assert np.allclose(clamped[covered(clamped)], [1.0, 0.5, 0.0])


# ---- no NaN or infinity reaches a pixel -------------------------------------------------------


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_shininess_zero_is_a_specular_factor_of_one(float_target, shading, model):
    # 0^0 = 1 as OpenGL defines it: wherever N.L > 0 the whole ks * Is is added.
    light = Light("l", specular=(1.0, 1.0, 1.0), diffuse=(0, 0, 0), position=(0.0, 0.0, 40.0))
    dull = replace(SHINY, shininess=0.0, ambient=(0.0, 0.0, 0.0))
    image = draw_float(
        float_target, scene_of((light,), material=dull, shading=shading, model=model)
    )
    assert np.isfinite(image).all()
    assert np.allclose(image[24, 24], 1.0, atol=1e-5)  # ks * Is, no diffuse, no ambient


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
@pytest.mark.parametrize("constant", [1.0, 0.0])
def test_light_at_the_surface(float_target, shading, model, constant):
    # The light exactly at the pole vertex (0, 0, 5) that the centre pixel shows: d = 0 and
    # L is undefined there; with constant = 0 the formula's att is infinite too.
    attenuation = Attenuation(constant, 1.0, 0.0)
    light = Light("l", ambient=(0.1, 0.1, 0.1), attenuation=attenuation, position=(0.0, 0.0, 5.0))
    for attenuate_ambient in (False, True):
        scene = scene_of(
            (light,), shading=shading, model=model, attenuate_ambient=attenuate_ambient
        )
        image = draw_float(float_target, scene)
        assert np.isfinite(image).all()
        assert covered(image).sum() > 100


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_light_inside_the_egg_lights_only_its_ambient(gl_context, shading, model):
    # The egg spans y = -5..5 around the origin, so a light at the origin is inside it: the
    # outer surface faces away from it (N.L < 0) and only ka * Ia is left, a uniform colour.
    light = Light("l", ambient=(0.25, 0.25, 0.25), attenuation=ATTENUATION, position=(0, 0, 0))
    scene = scene_of(
        (light,), shape=Egg(32), position=(0.0, -5.0, 0.0), shading=shading, model=model
    )
    image = headless.render_float(scene, SIZE)
    assert np.isfinite(image).all()
    assert np.allclose(image[covered(image)], 0.2 * 0.25, atol=1e-6)


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
@pytest.mark.parametrize("radius", [1e6, 1e20, 1e30, 1e300])
def test_huge_orbits(float_target, shading, model, radius):
    # 1e20: d * d overflows float32 (att -> 0); 1e300: beyond float32, clipped on upload.
    lights = (
        Light("near", orbit=Orbit(radius, 0.3, 0.2), attenuation=ATTENUATION),
        Light("far", orbit=Orbit(radius, 2.0, -0.4)),  # unattenuated: a light at infinity
    )
    image = draw_float(float_target, scene_of(lights, shading=shading, model=model))
    assert np.isfinite(image).all()
    # The unattenuated light still lights the side facing it (x < 0 at azimuth 2 rad).
    assert image[24, 18].sum() > image[24, 30].sum() + 0.1


def egg_lit_by(colour: float, **lighting: object) -> Scene:
    """The egg (centred on the origin) lit by a white light of `colour` in each channel."""
    light = Light("l", diffuse=(colour,) * 3, specular=(colour,) * 3, ambient=(0.1, 0.1, 0.1),
                  position=(6.0, 8.0, 12.0))  # fmt: skip
    return scene_of((light,), shape=Egg(32), position=(0.0, -5.0, 0.0), **lighting)


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_a_light_colour_beyond_float32_saturates_the_lit_egg(gl_context, shading, model):
    # 1e39 is a valid colour (finite, >= 0) but beyond float32: cast as is it became inf,
    # and inf times a specular factor of 0 NaN, black in the picture inside the highlight.
    huge = egg_lit_by(1e39, shading=shading, model=model)
    assert not np.isnan(headless.render_float(huge, SIZE)).any()
    # Wherever a light of colour 1e6 saturates the picture, one of 1e39 saturates it too.
    bright = headless.render(egg_lit_by(1e6, shading=shading, model=model), SIZE)
    saturated = (bright == 255).all(axis=-1)
    assert saturated.sum() > 100
    assert (headless.render(huge, SIZE)[saturated] == 255).all()


TOP = (FLOAT32_MAX,) * 3
OVERFLOWING = {
    # ka * Ga and ka * Ia overflow float32 (to inf before the cap), then emission is added
    "ambient terms": (replace(SHINY, ambient=TOP, emission=TOP),
                      Light("l", ambient=TOP, position=(0.0, 0.0, 20.0)),
                      {"global_ambient": TOP}),
    # kd * Id and ks * Is overflow; the specular factor is 0 away from the highlight
    "diffuse and specular": (replace(SHINY, diffuse=TOP, specular=TOP),
                             Light("l", diffuse=TOP, specular=TOP, position=(0.0, 0.0, 20.0)),
                             {}),
    # d * d overflows, so att = 0 (float32's verdict: too far to light anything), under
    # colour products that overflow, the ambient one attenuated too; emission shows the egg
    "attenuated to 0": (Material(ambient=TOP, diffuse=TOP, specular=TOP, shininess=20,
                                 emission=(0.0, 0.0, 0.25)),
                        Light("l", ambient=TOP, diffuse=TOP, specular=TOP,
                              attenuation=ATTENUATION, orbit=Orbit(1e30, 0.3, 0.2)),
                        {"attenuate_ambient": True}),
    # att = 1e6 (constant 1e-6) times the largest colour overflows
    "attenuated up": (replace(SHINY, diffuse=(1, 1, 1), specular=(1, 1, 1)),
                      Light("l", diffuse=TOP, specular=TOP, attenuation=Attenuation(1e-6, 0, 0),
                            position=(0.0, 0.0, 20.0)),
                      {}),
}  # fmt: skip


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
@pytest.mark.parametrize("case", list(OVERFLOWING))
def test_colour_products_beyond_float32_give_no_nan(float_target, shading, model, case):
    # Each colour is at most float32's largest (the renderer clips them), but their products
    # overflow; inf times a factor of 0 (attenuation, N.L, the specular power) would be NaN.
    material, light, lighting = OVERFLOWING[case]
    scene = scene_of((light,), material=material, shading=shading, model=model, **lighting)
    image = draw_float(float_target, scene)
    assert not np.isnan(image).any()
    assert covered(image).sum() > 100
    # +inf where the sum overflows (gouraud: 2^100 at most, its vertex cap), never -inf
    assert (image >= 0).all()


@pytest.mark.parametrize("position", [(0.0, 0.0, 20.0), (3.0, 4.0, 20.0), (-6.0, 2.0, 15.0)])
@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_gouraud_between_huge_and_small_vertex_colours_gives_no_nan(
    float_target, shading, model, position
):
    """kd 4 under a light of 1e38: vertices facing the light overflow, those beside them do
    not; interpolating float32's largest against a small colour gave NaN and -inf (a review
    found 6 and 3 NaN pixels), so unclamped vertex colours are capped at 2^100."""
    black = (0.0, 0.0, 0.0)
    material = Material(ambient=black, diffuse=(4.0, 4.0, 4.0), specular=black)
    light = Light("l", diffuse=(1e38, 1e38, 1e38), specular=black, position=position)
    image = draw_float(float_target, scene_of((light,), material=material, shading=shading,
                                              model=model))  # fmt: skip
    assert not np.isnan(image).any() and (image >= 0).all()
    assert covered(image).sum() > 100


def _facing_grid(size: int = 64) -> Mesh:
    """A 10 x 10 square in z = 0 whose vertex normals all point at (0, 0, 20): lit from
    there and seen from there, R.V and N.H are 1 up to rounding at every vertex."""
    xs = np.linspace(-5, 5, size)
    x, y = np.meshgrid(xs, xs, indexing="ij")
    positions = np.stack([x, y, np.zeros_like(x)], -1).reshape(-1, 3)
    normals = np.array([0.0, 0.0, 20.0]) - positions
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    index = np.arange(size * size).reshape(size, size)
    a, b, c, d = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    triangles = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], axis=None)
    return Mesh(positions.astype(np.float32), normals.astype(np.float32),
                triangles.reshape(-1, 3).astype(np.uint32))  # fmt: skip


@pytest.mark.parametrize("shininess", [1e6, 1e10, FLOAT32_MAX])
@pytest.mark.parametrize(("shading", "model"), SHADINGS[:4])
def test_a_specular_factor_never_passes_one(float_target, shading, model, shininess):
    """R.V or N.H of unit vectors rounds to 1 + an ulp in about a fifth of exact alignments,
    and (1 + 1e-6)^n is inf for a shininess of 1e10 (inf * 0 = NaN downstream): the factor
    is pow(min(x, 1), n), so the highlight is at most ks * Is (here 0.5)."""
    black = (0.0, 0.0, 0.0)
    material = Material(ambient=black, diffuse=black, specular=(0.5, 0.5, 0.5),
                        shininess=shininess)  # fmt: skip
    for attenuation in (Attenuation(), Attenuation(1.0, 0.0, FLOAT32_MAX)):  # att 1, and 0
        light = Light("l", diffuse=black, specular=(1.0, 1.0, 1.0), attenuation=attenuation,
                      position=(0.0, 0.0, 20.0))  # fmt: skip
        scene = scene_of((light,), material=material, shading=shading, model=model)
        image = draw_float(float_target, scene, mesh=_facing_grid())
        assert np.isfinite(image).all()
        # float32 rounding, and gouraud's interpolation (measured 4.4e-6)
        assert image.max() <= 0.5 * (1 + 1e-5)


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_a_material_colour_times_its_factor_is_capped_before_the_light_colour(
    float_target, shading, model
):
    # ka * Ia = 4e38 overflows float32 but ka * att * Ia = 2e38 does not: att goes into ka
    # first (capping ka * Ia at float32's largest first gave 1.7e38, 15 % off).
    black = (0.0, 0.0, 0.0)
    material = Material(ambient=(4.0, 4.0, 4.0), diffuse=black, specular=black)
    light = Light("l", diffuse=black, specular=black, ambient=(1e38, 1e38, 1e38),
                  attenuation=Attenuation(2.0, 0.0, 0.0), position=(0.0, 0.0, 20.0))  # fmt: skip
    scene = scene_of((light,), material=material, shading=shading, model=model,
                     attenuate_ambient=True)  # fmt: skip
    image = draw_float(float_target, scene)
    lit = image[covered(image)]
    assert lit.shape[0] > 100
    # gouraud's unclamped vertex colours are capped at 2^100 before interpolating
    expected = 2.0**100 if shading == "gouraud" else 2e38
    # float32 rounding, and gouraud's interpolation: measured 3e-8, gouraud 1.2e-6
    assert np.abs(lit.astype(np.float64) / expected - 1).max() < 1e-5


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
def test_zero_length_normals_light_only_ambient_and_emission(float_target, shading):
    sphere = uv_sphere(5.0, 32, 64)
    flat = Mesh(sphere.positions, np.zeros_like(sphere.normals), sphere.triangles)
    light = Light("l", ambient=(0.5, 0.5, 0.5), position=(0.0, 0.0, 20.0))
    glow = replace(SHINY, emission=(0.0, 0.0, 0.25))
    scene = scene_of((light,), material=glow, shading=shading, global_ambient=(0.5, 0, 0))
    image = draw_float(float_target, scene, mesh=flat)
    assert np.isfinite(image).all()
    # ke + ka * Ga + ka * Ia = (0, 0, 0.25) + 0.2 * (0.5, 0, 0) + 0.2 * 0.5
    assert np.allclose(image[covered(image)], [0.2, 0.1, 0.35], atol=1e-6)


@pytest.mark.parametrize(("shading", "model"), SHADINGS)
def test_back_faces_are_lit_one_sided(float_target, shading, model):
    # The camera inside the sphere sees only back faces. One-sided lighting keeps their
    # (outward) normals, as OpenGL's default does, so a light at the centre lights nothing
    # but its ambient term, and a light outside lights the inside where it faces outwards.
    inside = Camera(eye=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0), near=0.1)
    centre = Light("c", ambient=(0.5, 0.5, 0.5), position=(0.0, 0.0, 0.0))
    image = draw_float(
        float_target, scene_of((centre,), camera=inside, shading=shading, model=model)
    )
    assert np.isfinite(image).all()
    assert covered(image).all()
    assert np.allclose(image, 0.1, atol=1e-6)  # ka * Ia everywhere
    behind = Light("b", diffuse=(1, 1, 1), specular=(0, 0, 0), position=(0.0, 0.0, -30.0))
    image = draw_float(
        float_target, scene_of((behind,), camera=inside, shading=shading, model=model)
    )
    assert np.isfinite(image).all()
    # The far wall (-z) has outward normals towards the light: lit by its diffuse term,
    # kd * Id * N.L with N.L ~ 1 straight ahead.
    assert np.allclose(image[24, 24], SHINY.diffuse, atol=0.01)


def test_the_nan_check_can_fail(float_target):
    """A NaN the program makes reaches the float pixels, so the isfinite checks above can
    fail.

    The NaN here is the textbook v / length(v) of a zero normal, added to the colour (the
    lighting itself gates everything on N.L > 0, which a NaN fails)."""
    line = "    frag_color = vec4(color, 1.0);"
    assert line in _chunk_file("lit_fragment")
    broken = _chunk_file("lit_fragment").replace(
        line, "    frag_color = vec4(color + v_normal / length(v_normal), 1.0);"
    )
    sphere = uv_sphere(5.0, 32, 64)
    zero = Mesh(sphere.positions, np.zeros_like(sphere.normals), sphere.triangles)
    scene = scene_of((Light("l", position=(0.0, 0.0, 20.0)),))
    assert np.isfinite(draw_float(float_target, scene, mesh=zero)).all()
    image = draw_float(float_target, scene, mesh=zero, chunks={"lit_fragment": broken})
    assert np.isnan(image[covered(np.nan_to_num(image, nan=1.0))]).any()


# ---- the commands -----------------------------------------------------------------------------


def run_eggscene(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "eggscene", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        timeout=120,
    )


def test_render_command_writes_the_png(gl_context, tmp_path):
    out = tmp_path / "two.png"
    result = run_eggscene("render", "scenes/two_lights.yaml", "-o", str(out), "--size", "64x48")
    assert result.returncode == 0, result.stderr
    image = np.asarray(Image.open(out))
    assert image.shape == (48, 64, 3)
    expected = headless.render(load_scene(ROOT / "scenes/two_lights.yaml"), (64, 48))
    assert np.array_equal(image, expected)


def test_render_command_time_and_set(gl_context, tmp_path):
    out = tmp_path / "moved.png"
    args = ["--size", "32x32", "--set", "lights.blue.orbit.azimuth=135", "--time", "0.5"]
    result = run_eggscene("render", "scenes/two_lights.yaml", "-o", str(out), *args)
    assert result.returncode == 0, result.stderr
    scene = load_scene(ROOT / "scenes/two_lights.yaml", overrides=["lights.blue.orbit.azimuth=135"])
    assert np.array_equal(np.asarray(Image.open(out)), headless.render(scene, (32, 32), 0.5))


def test_render_command_without_egl_says_so_in_one_line(tmp_path):
    # glvnd finds no EGL vendor library: no EGL implementation at all.
    env = {"__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    out = tmp_path / "x.png"
    result = run_eggscene("render", "scenes/two_lights.yaml", "-o", str(out), env=env)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "no offscreen OpenGL" in lines[0], result.stderr
    assert "Traceback" not in result.stderr and not out.exists()


def test_gl_tests_skip_without_egl_and_fail_when_no_skips_are_allowed(tmp_path):
    # tests/conftest.py's gl_context, in a pytest run of its own where glvnd finds no EGL.
    (tmp_path / "pytest.ini").write_text("[pytest]\n")
    (tmp_path / "conftest.py").write_text((ROOT / "tests" / "conftest.py").read_text())
    (tmp_path / "test_gl.py").write_text("def test_draws(gl_context):\n    pass\n")
    no_egl = {"__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    outcomes = {}
    for no_skips in ("0", "1"):
        result = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", "test_gl.py"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            env={**os.environ, **no_egl, "EGGSCENE_NO_SKIPS": no_skips},
            timeout=120,
        )
        outcomes[no_skips] = (result.returncode, result.stdout)
    status, out = outcomes["0"]
    assert status == 0 and "1 skipped" in out and "no headless OpenGL context" in out, out
    status, out = outcomes["1"]
    assert status == 1 and "1 error" in out, out
    assert "no headless OpenGL context" in out and "EGGSCENE_NO_SKIPS=1 allows no skips" in out


def test_render_command_reports_scene_errors(tmp_path):
    result = run_eggscene("render", "scenes/two_lights.yaml", "-o", str(tmp_path / "x.png"),
                          "--set", "lights.blue.color=[2, 0]")  # fmt: skip
    assert result.returncode == 1 and "Traceback" not in result.stderr


def test_shader_command_prints_the_program_without_gl():
    result = run_eggscene("shader", "scenes/two_lights.yaml", "--preprocessed")
    assert result.returncode == 0, result.stderr
    assert "#define NUM_LIGHTS 2" in result.stdout
    assert "---- vertex shader ----" in result.stdout
    assert "---- fragment shader ----" in result.stdout
    assert "u_ke" not in result.stdout  # no emission in that scene
    assert "#if" not in result.stdout


def test_egg_scene_never_imports_the_teapot(gl_context):
    code = (
        "import sys\n"
        "from eggscene.gl.headless import render\n"
        "from eggscene.config.loader import load_scene\n"
        "render(load_scene('scenes/two_lights.yaml'), (16, 16))\n"
        "assert 'eggscene.geometry.egg' in sys.modules\n"
        "print('eggscene.geometry.teapot' in sys.modules)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "False"
