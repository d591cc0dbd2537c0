"""The grader's probe: light_term evaluated on the GPU, one pixel of a float framebuffer per
input, read back as the shader computed it (NaN included)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

probe = pytest.importorskip("eggscene.gl.probe",
                            reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.grade.formula import term  # noqa: E402
from eggscene.grade.inputs import pack, random_inputs  # noqa: E402
from eggscene.shading.program import ShaderError  # noqa: E402

CORRECT = Path(__file__).resolve().parents[1] / "data" / "light_term" / "correct" / "plain.glsl"
SIGNATURE = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n"


def test_a_correct_function_gives_the_references_values(gl_context):
    x = random_inputs(3000)  # not a multiple of the probe's row
    got = probe.evaluate(probe.compile_probe("plain.glsl", CORRECT.read_text()), pack(x))
    assert got.shape == (3000, 3)
    np.testing.assert_allclose(got, term(x), rtol=2e-3, atol=2e-3)
    assert np.abs(got - term(x)).max() > 0  # float32 on the GPU: not a copy of numpy's


def test_each_input_lands_in_its_own_pixel(gl_context):
    text = SIGNATURE + "{\n    return P;\n}\n"  # the point, unchanged
    x = random_inputs(600)
    got = probe.evaluate(probe.compile_probe("p.glsl", text), pack(x))
    np.testing.assert_allclose(got, x.point, rtol=1e-6)


def test_nan_comes_through(gl_context):
    text = SIGNATURE + "{\n    return vec3(sqrt(-1.0 - N.x * N.x), 1.0, 1.0);\n}\n"
    got = probe.evaluate(probe.compile_probe("nan.glsl", text), pack(random_inputs(100)))
    assert np.isnan(got[:, 0]).all() and (got[:, 1] == 1.0).all()


def test_a_compile_error_is_located_in_the_file(gl_context):
    with pytest.raises(ShaderError, match=r"bad\.glsl:2: "):
        probe.compile_probe("bad.glsl", SIGNATURE + "{ return Q; }\n")
