"""`output.encoding: srgb` and `output.exposure` on the GPU: the encoded picture against the
IEC encoding of the linear float render, against OpenGL's own sRGB framebuffer
(GL_FRAMEBUFFER_SRGB, Mesa), and against the CPU reference."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from eggscene.cpu import explain, formula
from eggscene.gl import headless
from eggscene.scene import Output

pytest.importorskip("eggscene.gl.renderer", reason="pyglet's OpenGL (EGL) cannot be loaded here")

SIZE = ["window.size=[96,96]"]
SRGB = Output(encoding="srgb")


def with_output(scene, **output):
    return dataclasses.replace(scene, output=dataclasses.replace(scene.output, **output))


def random_states(seed: int, count: int) -> list[list[str]]:
    """`count` overrides of two_lights.yaml: shading, model, the lights' places and colours,
    the background."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(count):
        c = rng.uniform(0.0, 1.0, size=(3, 3)).round(3)
        states.append([
            f"lighting.shading={rng.choice(['phong', 'gouraud', 'flat'])}",
            f"lighting.model={rng.choice(['phong', 'blinn'])}",
            f"lights[0].orbit.azimuth={rng.uniform(0, 360):.1f}",
            f"lights[1].orbit.elevation={rng.uniform(-80, 80):.1f}",
            f"lights[0].color=[{c[0, 0]},{c[0, 1]},{c[0, 2]}]",
            f"lights[1].color=[{c[1, 0]},{c[1, 1]},{c[1, 2]}]",
            f"window.background=[{c[2, 0]},{c[2, 1]},{c[2, 2]}]",
        ])  # fmt: skip
    return states


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("path", ["scenes/teapot.yaml", "scenes/two_lights.yaml"])
def test_srgb_render_is_the_iec_encoding_of_the_linear_float_render(gl_context, path, shading):
    scene = load_scene(path, [*SIZE, f"lighting.shading={shading}"])
    linear = headless.render_float(scene, clamp=True).astype(np.float64)
    expected = np.round(formula.encode(SRGB, linear) * 255)
    got = headless.render(with_output(scene, encoding="srgb")).astype(np.float64)
    assert np.abs(got - expected).max() <= 1
    assert (got != headless.render(scene)).mean() > 0.05  # the encoding did change the picture


def _srgb_framebuffer_render(scene) -> np.ndarray:
    """`scene` (linear) drawn into a GL_SRGB8_ALPHA8 framebuffer with GL_FRAMEBUFFER_SRGB on:
    OpenGL's own encoding of the shader's output."""
    from pyglet import gl

    target = headless.Offscreen(scene.window.size)
    try:
        fbo, color, depth = target._framebuffer(gl.GL_SRGB8_ALPHA8, 0)
        width, height = scene.window.size
        pixels = np.empty((height, width, 3), dtype=np.uint8)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo)
        gl.glEnable(gl.GL_FRAMEBUFFER_SRGB)
        try:
            headless.shared_renderer(scene).draw(size=(width, height))
            gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
            gl.glReadPixels(0, 0, width, height, gl.GL_RGB, gl.GL_UNSIGNED_BYTE,
                            pixels.ctypes.data)  # fmt: skip
        finally:
            gl.glDisable(gl.GL_FRAMEBUFFER_SRGB)
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
            gl.glDeleteFramebuffers(1, (gl.GLuint * 1)(fbo))
            gl.glDeleteRenderbuffers(2, (gl.GLuint * 2)(color, depth))
        return pixels[::-1].copy()
    finally:
        target.close()


@pytest.mark.parametrize("overrides", random_states(28, 4))
def test_the_shader_encoding_agrees_with_the_srgb_framebuffer(gl_context, overrides):
    scene = load_scene("scenes/two_lights.yaml", [*SIZE, *overrides])
    by_gl = _srgb_framebuffer_render(scene).astype(int)
    ours = headless.render(with_output(scene, encoding="srgb")).astype(int)
    assert np.abs(by_gl - ours).max() <= 1
    assert not np.array_equal(by_gl, headless.render(scene))  # GL did encode


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_exposure_multiplies_before_the_clamp(gl_context, shading):
    scene = load_scene("scenes/teapot.yaml", [*SIZE, f"lighting.shading={shading}"])
    linear = headless.render_float(scene, clamp=False).astype(np.float64)
    got = headless.render(with_output(scene, exposure=-1.5)).astype(np.float64)
    expected = np.round(np.clip(linear * 2**-1.5, 0, 1) * 255)
    covered = np.any(linear > 0, axis=2)
    assert np.abs(got - expected)[covered].max() <= 1
    assert covered.mean() > 0.1


def test_explain_gives_the_gpu_pixel_with_srgb_and_exposure(gl_context):
    scene = load_scene("scenes/teapot.yaml", [*SIZE, "output.encoding=srgb",
                                              "output.exposure=0.5"])  # fmt: skip
    image = headless.render(scene)
    for x, y in [(48, 48), (40, 30), (60, 55), (2, 2)]:
        e = explain.explain(scene, [(x, y)])[0]
        assert np.array_equal(e.encoded, formula.encode(SRGB, e.color))
        assert np.abs(image[y, x].astype(int) - e.rgb8).max() <= 1


@pytest.mark.parametrize(("args", "tagged"), [
    (["--set", "output.encoding=srgb"], True), ([], False),
    (["--compare", "output.encoding=srgb"], False),  # a linear left half: not all sRGB
    (["--set", "output.encoding=srgb", "--compare", "lighting.model=blinn"], True),
])  # fmt: skip
def test_a_png_written_with_srgb_carries_the_srgb_chunk(gl_context, tmp_path, args, tagged):
    from PIL import Image

    from eggscene import cli

    out = tmp_path / "out.png"
    assert cli.main(["render", "scenes/teapot.yaml", "--size", "32x32", *args,
                     "-o", str(out)]) == 0  # fmt: skip
    assert (Image.open(out).info.get("srgb") == 0) is tagged
    assert (b"sRGB" in out.read_bytes()) is tagged
