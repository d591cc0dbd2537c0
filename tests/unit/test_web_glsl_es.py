"""The desktop program's GLSL as GLSL ES 3.00: the same text but where the languages differ."""

from __future__ import annotations

import itertools

import pytest

from eggscene.shading.assemble import assemble
from eggscene.shading.program import ProgramKey
from eggscene.web import adapter, glsl_es

KEYS = [
    ProgramKey(num_lights=n, shading=shading, specular=specular, two_sided=two_sided,
               attenuation=True, spot=True, directional=True, emission=True)
    for n, shading, specular, two_sided in itertools.product(
        (0, 1, 8), ("phong", "gouraud", "flat"), ("phong", "blinn", None), (False, True))
]  # fmt: skip


@pytest.mark.parametrize("key", KEYS, ids=str)
def test_es_stages_are_the_assembled_ones_but_the_version_line(key):
    stages = adapter.stage_sources(key, glsl_es.FLAT_VERTEX)
    for stage in ("vertex", "fragment"):
        desktop = stages[stage]
        es = glsl_es.to_es(desktop)
        assert es.startswith("#version 300 es\nprecision highp float;\nprecision highp int;\n")
        assert es.split("\n")[3:] == desktop.split("\n")[1:]
        assert "#include" not in es.replace("// #include", "")
    if key.shading != "flat":
        assert stages["vertex"] == assemble(key, "vertex").text
    assert stages["fragment"] == assemble(key, "fragment").text


def test_flat_vertex_lights_the_triangle_with_the_geometry_stages_chunks():
    key = ProgramKey(num_lights=2, shading="flat", two_sided=True)
    vertex = adapter.stage_sources(key, glsl_es.FLAT_VERTEX)["vertex"]
    geometry = assemble(key, "geometry")
    for chunk in ("safe_math", "material_pars", "lights_pars", "lighting", "face_normal"):
        assert chunk in geometry.chunks
        # each chunk's last line of its own (an #include is replaced by the included text)
        lines = geometry.chunk_texts[chunk].strip().split("\n")
        assert [line for line in lines if not line.startswith("#include")][-1] in vertex
    assert "flat out vec3 g_color;" in vertex and "flat out vec3 g_back_color;" in vertex
    assert "flat in vec3 g_color;" in assemble(key, "fragment").text


def test_anything_but_an_assembled_desktop_stage_is_refused():
    with pytest.raises(ValueError, match="330 core"):
        glsl_es.to_es("#version 450\nvoid main() {}\n")
