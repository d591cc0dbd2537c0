"""The exported page as a file: self-contained, small, the scene's meshes and program in it."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest

from eggscene import geometry
from eggscene.shading.program import ProgramKey
from eggscene.web import adapter, glsl_es
from eggscene.web.page import SIZE_LIMIT, page_html

ROOT = Path(__file__).resolve().parents[2]
SCENES = sorted((Path(__file__).resolve().parents[2] / "scenes").glob("*.yaml"))


def data_of(text: str) -> dict:
    match = re.search(r'<script type="application/json" id="eggscene-data">(.*?)</script>', text,
                      re.S)  # fmt: skip
    return json.loads(match.group(1))


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_each_shipped_scene_is_one_small_file_that_names_no_address(path):
    text = page_html(adapter.load(path))
    assert len(text.encode("utf-8")) <= SIZE_LIMIT
    assert not re.search(r"https?:|//[a-z0-9.-]+\.[a-z]{2,}/|\bsrc=|\bhref=|fetch\(|XMLHttp", text)
    assert "default-src 'none'" in text  # the page's policy: the browser fetches nothing


def test_the_meshes_are_the_float32_ones_the_renderer_uploads():
    scene = adapter.load(SCENES[-1])  # two_lights
    data = data_of(page_html(scene))
    (mesh,) = data["scene"]["meshes"]
    built = geometry.build(scene.objects[0].shape, np.float32)
    positions = np.frombuffer(base64.b64decode(mesh["positions"]), "<f4").reshape(-1, 3)
    indices = np.frombuffer(base64.b64decode(mesh["indices"]), "<u2").reshape(-1, 3)
    np.testing.assert_array_equal(positions, built.positions)
    np.testing.assert_array_equal(indices, built.triangles)


def test_the_program_is_the_scenes_key_and_the_values_one_has_every_value_term():
    scene = adapter.load(SCENES[-1], ["lighting.shading=gouraud"])
    programs = data_of(page_html(scene))["programs"]
    key = ProgramKey.for_scene(scene)
    assert programs["scene"]["key"] == adapter.key_fields(key)
    assert programs["scene"]["vertex"] == glsl_es.to_es(
        adapter.stage_sources(key, glsl_es.FLAT_VERTEX)["vertex"])
    assert programs["scene"]["uniforms"] == list(key.uniforms())
    values = programs["values"]["key"]
    assert values["emission"] and values["attenuation"] and values["specular"] == "phong"
    assert "#define USE_EMISSION" in programs["values"]["fragment"].replace("\n#line", "") \
        or "#define USE_EMISSION" in programs["values"]["vertex"]


def test_the_script_cannot_be_ended_early_by_the_scenes_text():
    scene = adapter.load(SCENES[-1], ["title='</script><script>alert(1)</script>'"])
    text = page_html(scene)
    assert text.count("</script>") == 2  # the data's and the page's own
    assert data_of(text)["scene"]["title"] == "</script><script>alert(1)</script>"


def test_the_page_gets_every_material_value_of_the_materials_table():
    from eggscene.scene import Material
    from eggscene.shading import materials

    m = Material(ambient=(0.1, 0.2, 0.3), shininess=7.0, name="m")
    data = adapter._material(m)
    for member in materials.MEMBERS:
        value = member.scene_value(m)
        assert data[member.source] == (list(value) if isinstance(value, tuple) else value)
    assert dict(adapter.MATERIAL_UNIFORMS)["ka"] == "ambient"


def test_the_markers_are_the_window_s_shapes_and_program():
    from eggscene.gl import overlay_shapes

    markers = adapter.markers()
    octahedron = markers["shapes"]["point"]
    assert len(octahedron["positions"]) == 18 and len(octahedron["triangles"]) == 24
    assert len(octahedron["edges"]) == 2 * 12  # each of its 12 edges once, for the outline
    arrow = overlay_shapes.arrow()
    assert markers["shapes"]["directional"]["triangles"] == arrow.triangles.ravel().tolist()
    assert markers["vertex"] == overlay_shapes.MARKER_VERTEX  # the window's text, one copy
    data = json.loads(re.search(r'id="eggscene-data">(.*?)</script>', page_html(
        adapter.load(ROOT / "scenes" / "two_lights.yaml")), re.S).group(1))
    assert data["markers"]["fragment"].startswith(glsl_es.ES_PREAMBLE)
    assert "SHADE_FLOOR" not in data["markers"]["fragment"]


def test_a_function_scene_s_page_names_the_file_only(tmp_path):
    (tmp_path / "mine.glsl").write_text(
        "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n"
        "{\n    return m.kd * max(dot(N, V), 0);\n}\n")
    (tmp_path / "s.yaml").write_text((ROOT / "scenes" / "two_lights.yaml").read_text().replace(
        "lighting:", "lighting:\n  function: mine.glsl", 1))
    text = page_html(adapter.load(tmp_path / "s.yaml"))
    assert str(tmp_path) not in text and '"function":"mine.glsl"' in text
    assert "max(dot(N, V), 0.0)" in text  # unchecked here: the literals as floats
