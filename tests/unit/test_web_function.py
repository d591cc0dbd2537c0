"""The student's `light_term` (GLSL 3.30) made GLSL ES 3.00 for the page, as plain strings:
no GL (`tests/gl/test_web_function.py` compiles it)."""

from __future__ import annotations

import pytest

from eggscene.shading.assemble import program_sources
from eggscene.shading.program import ProgramKey, ShaderError
from eggscene.web import function, glsl_es

TERM = """vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    vec3 L = normalize(light.position.xyz - P);  // 1 in a comment stays
    float att = 1 / (light.constant + light.linear * 2);
    return m.kd * light.diffuse * max(dot(N, L), 0) * att;
}
"""


@pytest.mark.parametrize(("written", "as_es"), [
    ("max(nl, 0)", "max(nl, 0.0)"),
    ("1 / d", "1.0 / d"),
    ("pow(s, 2) + vec3(1, 0, 0)", "pow(s, 2.0) + vec3(1.0, 0.0, 0.0)"),
    ("x = 1.5 + 2e3 + .5 + 1.f + 0x1F + 3u", "x = 1.5 + 2e3 + .5 + 1.f + 0x1F + 3u"),
    ("int k = 2; x = 3", "int k = 2; x = 3.0"),
    ("const int n = 4;", "const int n = 4;"),
    ("bool lit = nl > 0;", "bool lit = nl > 0.0;"),
    ("float a[3]; a[1] = 1", "float a[3]; a[1] = 1.0"),
    ("for (int i = 0; i < 3; ++i) { x += 1; }", "for (int i = 0; i < 3; ++i) { x += 1.0; }"),
    ("x = 1 / 2 + 7 % 3 + (5 << 1)", "x = 1 / 2 + 7 % 3 + (5 << 1)"),  # ints, as 3.30 has them
    ("x = int(3) + float(4) + ivec2(1, 2).x", "x = int(3) + float(4.0) + ivec2(1, 2).x"),
    ("switch (k) { case 1: x = 2; }", "switch (k) { case 1: x = 2.0; }"),
    ("// 1 / 2\n#define K 3\n/* 4 */ x = 5", "// 1 / 2\n#define K 3\n/* 4 */ x = 5.0"),
])  # fmt: skip
def test_float_literals_writes_as_floats_the_ints_glsl_330_converts(written, as_es):
    assert function.float_literals(written) == as_es


@pytest.mark.parametrize("written", [
    "float x = y * ((1 + 2) / 2);",  # 3.30: y * 1; as floats it would be 1.5 * y
    "x = (7 % 3) * y",
    "x = (1 + 5) / 2 * y",  # 3.30: 3 * y
    "x = 7 / (1 + 1) * y",  # 3.30: 3 * y
    "float k = 010 * y;",  # octal 8, not 10.0
])  # fmt: skip
def test_float_literals_leaves_a_text_whose_value_floats_would_change_as_written(written):
    assert function.float_literals(written) == written


def test_an_int_group_without_division_and_a_calls_arguments_are_still_converted():
    assert function.float_literals("x = y * (1 + 2) + max(d / 2, 0) + (1 - 4) / d") == (
        "x = y * (1.0 + 2.0) + max(d / 2.0, 0.0) + (1.0 - 4.0) / d")


def test_float_literals_keeps_every_line_where_it_was():
    out = function.float_literals(TERM)
    assert out.count("\n") == TERM.count("\n")
    assert "1.0 / (light.constant + light.linear * 2.0)" in out
    assert "max(dot(N, L), 0.0)" in out and "// 1 in a comment stays" in out


def test_page_key_takes_the_file_as_written_when_it_compiles():
    key = ProgramKey(num_lights=1, function=("mine.glsl", TERM))
    checked = []
    assert function.page_key(key, checked.append, glsl_es.FLAT_VERTEX) is key
    assert "fragment" in [s.stage for s in checked]  # phong lights there
    assert checked[0].text.startswith(glsl_es.ES_PREAMBLE)


def test_page_key_takes_the_float_literals_when_only_they_compile():
    key = ProgramKey(num_lights=1, shading="gouraud", function=("mine.glsl", TERM))

    def check(source):
        if "max(dot(N, L), 0)" in source.text:  # as an ES compiler refuses an int there
            raise ShaderError("mine.glsl:5: no max(float, int)")

    out = function.page_key(key, check, glsl_es.FLAT_VERTEX)
    assert out.function == ("mine.glsl", function.float_literals(TERM))


def test_page_key_reports_the_file_as_written_where_neither_compiles():
    key = ProgramKey(num_lights=1, shading="flat", function=("mine.glsl", TERM))
    seen = []

    def check(source):
        seen.append(source.stage)
        raise ShaderError("GLSL compile error in the vertex stage:\nmine.glsl:4: 0:4(5): error")

    with pytest.raises(ShaderError) as error:
        function.page_key(key, check, glsl_es.FLAT_VERTEX)
    first = str(error.value).splitlines()[0]
    assert first.startswith("mine.glsl:4: 0:4(5): error (the page's GLSL ES 3.00 refuses it")
    assert seen == ["vertex", "vertex"]  # flat lights in its vertex stage, in the page


def test_es_source_locates_a_line_past_the_preamble():
    key = ProgramKey(num_lights=1, function=("mine.glsl", TERM))
    desktop = next(s for s in program_sources(key) if s.stage == "fragment")
    es = function.es_source(desktop)
    lines = es.text.split("\n")
    at = next(i for i, line in enumerate(lines) if "float att = 1 /" in line)
    assert es.origins[at] == ("light_function", 4)
    assert es.flat_text.split("\n")[at] == lines[at]
