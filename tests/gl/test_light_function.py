"""The student's `light_term` (`lighting.function`) in every shading and with every light
type: a correct one draws the built-in formula's picture within 1 level; a broken one is a
compile error located in the student's file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene

headless = pytest.importorskip("eggscene.gl.headless",
                               reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.shading.program import ShaderError  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "three_light_types.yaml"  # a point, a directional and a spot light
REFERENCE = ROOT / "tests" / "data" / "light_term" / "correct" / "reference.glsl"
SIZE = (96, 96)
VARIANTS = [
    (),
    ("lighting.model=blinn",),
    ("lighting.viewer=infinite",),
    ("lighting.two_sided=true",),
    ("lights.lamp.attenuation={constant: 1, linear: 0, quadratic: 0}",),  # no attenuation
    ("materials.porcelain.emission=[0.1, 0.0, 0.2]",),
    ("materials.porcelain.specular=[0, 0, 0]",),  # a program without specular today
]


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: v[0].split("=")[0] if v else "plain")
@pytest.mark.parametrize("only", [None, "lamp", "sky", "spot"])
def test_a_correct_function_draws_the_built_in_picture(gl_context, shading, variant, only):
    overrides = [f"lighting.shading={shading}", *variant]
    if only is not None:
        overrides += [f"lights.{name}.enabled=false" for name in ("lamp", "sky", "spot")
                      if name != only]
    built_in = headless.render(load_scene(SCENE, overrides), SIZE).astype(int)
    scene = load_scene(SCENE, [*overrides, f"lighting.function={REFERENCE}"])
    assert scene.lighting.function == str(REFERENCE)
    theirs = headless.render(scene, SIZE).astype(int)
    assert built_in[..., :3].max() > 60  # something lit
    assert np.abs(theirs - built_in).max() <= 1


def test_the_function_is_what_draws(gl_context, tmp_path):
    red = tmp_path / "red.glsl"
    red.write_text("vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n"
                   "{\n    return vec3(0.25, 0.0, 0.0);\n}\n")
    scene = load_scene(SCENE, [f"lighting.function={red}", "lighting.global_ambient=[0,0,0]"])
    pixel = headless.render(scene, SIZE)[SIZE[1] // 2, SIZE[0] // 2]
    assert tuple(pixel[:3]) == (191, 0, 0)  # three lights of 0.25: 0.75 * 255


def test_a_compile_error_names_the_students_file_and_line(gl_context, tmp_path):
    bad = tmp_path / "my_light.glsl"
    bad.write_text("vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n"
                   "    float x = 1.0;\n    return m.kd * dot(N, L) + x;\n}\n")
    with pytest.raises(ShaderError, match=r"my_light\.glsl:4: .*L' undeclared"):
        headless.render(load_scene(SCENE, [f"lighting.function={bad}"]), SIZE)


def test_the_starter_template_compiles_and_draws(gl_context, tmp_path):
    from eggscene.grade.template import template

    starter = tmp_path / "starter.glsl"
    starter.write_text(template())
    image = headless.render(load_scene(SCENE, [f"lighting.function={starter}"]), SIZE)
    assert image[..., :3].max() > 60


def test_explain_shows_the_students_pixel_beside_the_reference(gl_context, capsys):
    from eggscene.cli import main

    assert main(["explain", str(SCENE), "--pixel", "48,48", "--size", "96x96", "--set",
                 f"lighting.function={REFERENCE}"]) == 0
    out = capsys.readouterr().out
    assert "student's light_term (reference.glsl) on the GPU" in out
    assert "student - reference = (0, 0, 0) levels" in out
