"""`eggscene export SCENE -o page.html` with the student's `light_term`: the page's GLSL ES
3.00 stages compiled at export by Mesa (which takes `#version 300 es` in the headless
context), so what ES refuses is a located error and no page."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggscene.cli import main
from eggscene.config.loader import load_scene

headless = pytest.importorskip("eggscene.gl.headless",
                               reason="pyglet's OpenGL (EGL) cannot be loaded here")

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "three_light_types.yaml"

INTS = """vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    vec3 L = light.position.w == 0 ? light.position.xyz : normalize(light.position.xyz - P);
    float nl = max(dot(N, L), 0);
    return m.ka * light.ambient + m.kd * light.diffuse * nl / 1;
}
"""
"""Correct GLSL 3.30 that GLSL ES 3.00 refuses as written (int literals where floats go)."""

INT_VARIABLE = """vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    int k = 2;
    float nl = max(dot(N, normalize(light.position.xyz - P)), 0.0);
    return m.kd * light.diffuse * nl * k;
}
"""
"""GLSL 3.30 (k converted to float) that no rewriting of literals makes ES: line 5."""


def scene_with(tmp_path: Path, text: str) -> Path:
    (tmp_path / "mine.glsl").write_text(text)
    path = tmp_path / "s.yaml"
    path.write_text(SCENE.read_text().replace("lighting:", "lighting:\n  function: mine.glsl", 1))
    return path


@pytest.mark.parametrize("text", [INTS, INT_VARIABLE])
def test_the_desktop_compiles_both(gl_context, tmp_path, text):
    scene = load_scene(scene_with(tmp_path, text))
    assert scene.lighting.function.endswith("mine.glsl")
    assert headless.render(scene, (32, 32)).max() > 0


def test_int_literals_are_written_as_floats_in_the_page(gl_context, tmp_path, capsys):
    out = tmp_path / "p.html"
    assert main(["export", str(scene_with(tmp_path, INTS)), "-o", str(out)]) == 0
    page = out.read_text()
    assert "max(dot(N, L), 0.0)" in page and "nl / 1.0" in page
    assert "max(dot(N, L), 0)" not in page
    assert str(tmp_path) not in page  # the file by its name only


def test_what_es_refuses_is_a_located_error_and_no_page(gl_context, tmp_path, capsys):
    out = tmp_path / "p.html"
    assert main(["export", str(scene_with(tmp_path, INT_VARIABLE)), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    first = err.splitlines()[0]
    assert first.startswith("eggscene export: mine.glsl:5: ") and "GLSL ES 3.00" in first, err
    assert "> 5 |     return m.kd * light.diffuse * nl * k;" in err  # the file's own line
    assert not out.exists()
