"""The material's uniform table: from the scene's Material to GLSL's struct Material, its
uniforms and their back-face twins, the accessors, the upload policy and the CPU reference's
reading, all from `shading.materials.MEMBERS`. No GL here."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from eggscene.cpu.formula import reflectances
from eggscene.scene import Lighting, Material
from eggscene.scene.material import MATERIAL
from eggscene.shading import materials
from eggscene.shading.assemble import program_sources
from eggscene.shading.diagnostics import preprocess
from eggscene.shading.program import ProgramKey, wide_range
from eggscene.shading.table import Member

MATERIAL_VALUES = Material(ambient=(0.1, 0.2, 0.3), diffuse=(0.4, 0.5, 0.6),
                           specular=(0.7, 0.8, 0.9), shininess=200.0,
                           emission=(1.0, 1.5, 2.0))  # fmt: skip


def test_each_member_is_a_key_of_the_scenes_material():
    keys = {f.key for f in MATERIAL.fields}
    for m in materials.MEMBERS:
        assert m.source in {f.name for f in dataclasses.fields(Material)}
        assert m.source in keys, f"{m.source} is not a key of the material's field table"
        assert m.symbol is not None  # `eggscene explain` prints each
    assert [m.name for m in materials.MEMBERS] == ["ka", "kd", "ks", "shininess", "ke"]


def test_values_come_off_the_scene_material():
    values = {m.name: m.value(MATERIAL_VALUES) for m in materials.MEMBERS}
    assert values == {"ka": (0.1, 0.2, 0.3), "kd": (0.4, 0.5, 0.6), "ks": (0.7, 0.8, 0.9),
                      "shininess": 200.0, "ke": (1.0, 1.5, 2.0)}  # fmt: skip
    assert materials.colours(MATERIAL_VALUES) == [(0.1, 0.2, 0.3), (0.4, 0.5, 0.6),
                                                  (0.7, 0.8, 0.9), (1.0, 1.5, 2.0)]  # fmt: skip


def test_uploaded_replaces_every_table_value_and_nothing_else():
    named = dataclasses.replace(MATERIAL_VALUES, name="porcelain")
    doubled = materials.uploaded(named, lambda v: tuple(2 * x for x in v)
                                 if isinstance(v, tuple) else 2 * v)  # fmt: skip
    assert doubled == Material((0.2, 0.4, 0.6), (0.8, 1.0, 1.2), (1.4, 1.6, 1.8), 400.0,
                               (2.0, 3.0, 4.0), name="porcelain")  # fmt: skip


def test_the_reference_reads_the_table_with_the_presets_limit():
    m = reflectances(MATERIAL_VALUES, Lighting(shininess_limit=128.0))
    assert m.shininess == 128.0 and m.ka.dtype == np.float64
    np.testing.assert_array_equal(m.ke, [1.0, 1.5, 2.0])
    assert reflectances(MATERIAL_VALUES, Lighting()).shininess == 200.0


def test_the_presets_limit_keeps_an_unlimited_material_itself():
    lighting = Lighting(shininess_limit=128.0)
    assert lighting.limited(Material(shininess=20.0)) == Material(shininess=20.0)
    assert lighting.limited(MATERIAL_VALUES).shininess == 128.0


def _struct_fields(code: str) -> list[tuple[str, str]]:
    body = re.search(r"struct Material \{(.*?)\};", code, re.S).group(1)
    return re.findall(r"^\s*(\w+)\s+(\w+);", body, re.M)


@pytest.mark.parametrize("lights", [0, 2])
@pytest.mark.parametrize(
    "names",
    [(), ("USE_SPECULAR",), ("USE_EMISSION", "TWO_SIDED"), ("USE_SPECULAR", "TWO_SIDED")],
)
def test_the_declaration_has_the_members_of_its_defines(lights, names):
    defines = {"NUM_LIGHTS": str(lights), **dict.fromkeys(names, "")}
    text = "".join(f"#define {n} {v}\n" for n, v in defines.items()) + materials.declaration()
    code = preprocess(text)
    present = materials.members(defines)
    assert _struct_fields(code) == [(m.glsl_type, m.name) for m in present]
    declared = re.findall(r"^uniform \w+ (\w+);", code, re.M)
    assert tuple(declared) == materials.uniform_names(defines)
    assert ("u_back_ka" in declared) == ("TWO_SIDED" in names)
    assert ("u_kd" in declared) == (lights > 0)
    for back, function in ((False, "front_material"), (True, "back_material")):
        if back and "TWO_SIDED" not in names:
            assert f"Material {function}()" not in code
            continue
        body = re.search(rf"Material {function}\(\)\n\{{(.*?)\}}", code, re.S).group(1)
        assigned = re.findall(r"m\.(\w+) = (\w+);", body)
        assert assigned == [(m.name, materials.uniform_name(m, back)) for m in present]


def test_the_compiled_in_chunk_is_the_generated_one():
    key = ProgramKey(num_lights=2, specular="phong", emission=True, two_sided=True)
    (fragment,) = [s for s in program_sources(key) if s.stage == "fragment"]
    assert fragment.chunk_texts[materials.CHUNK] == materials.declaration()
    uniforms = key.uniforms()
    assert {"u_ka", "u_kd", "u_ks", "u_shininess", "u_ke", "u_back_ka", "u_back_kd",
            "u_back_ks", "u_back_shininess", "u_back_ke"} <= set(uniforms)  # fmt: skip


def test_a_new_row_follows_into_the_glsl_the_uniforms_and_the_range(monkeypatch):
    # What a new material key (say a rim colour) gets from its one row, untouched elsewhere.
    rim = Member("rim", "vec3", "emission", None, "rim colour", symbol="kr")
    monkeypatch.setattr(materials, "MEMBERS", (*materials.MEMBERS, rim))
    text = materials.declaration()
    assert "uniform vec3 u_rim;" in text and "uniform vec3 u_back_rim;" in text
    assert "    vec3 rim;" in text and "    m.rim = u_back_rim;" in text
    assert {"u_rim", "u_back_rim"} <= set(ProgramKey(two_sided=True).uniforms())
    assert materials.colours(MATERIAL_VALUES)[4:] == [(1.0, 1.5, 2.0)]  # wide_range's


def test_the_range_decision_reads_every_colour_of_the_table():
    from eggscene.scene import Egg, Node, Scene

    for m in materials.MEMBERS:
        if m.glsl_type == "vec3":
            huge = dataclasses.replace(Material(), **{m.source: (1e13, 0.0, 0.0)})
            scene = Scene("s", objects=(Node("n", shape=Egg(), material=huge),))
            assert wide_range(scene), m.name
