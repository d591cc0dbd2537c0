"""The lights' uniform table: one name from the scene's Light to the GLSL, the declaration
generated from it, each field under its define. No GL here."""

from __future__ import annotations

import dataclasses
import math
import re

import pytest

from eggscene.scene import Attenuation, Light
from eggscene.scene.light import Spot
from eggscene.shading import lights
from eggscene.shading.assemble import program_sources
from eggscene.shading.diagnostics import preprocess
from eggscene.shading.program import ProgramKey

LIGHT = Light("key", diffuse=(0.1, 0.2, 0.3), specular=(0.4, 0.5, 0.6), ambient=(0.7, 0.8, 0.9),
              attenuation=Attenuation(1.5, 0.25, 0.125))  # fmt: skip
SPOT_LIGHT = Light("lamp", type="spot", spot=Spot(direction=(0, -1, 0), cutoff=0.5, exponent=4))


def test_each_member_is_named_as_the_scene_names_it():
    for member in lights.MEMBERS:
        if member.source is None:
            assert member in lights.PER_FRAME
            continue
        *path, last = member.source.split(".")
        converted = member.convert.__name__ + "_" if member.convert is not None else ""
        assert member.name == converted + last  # `linear` stays `linear`; cos(cutoff) cos_cutoff
        owner = SPOT_LIGHT
        for part in path:
            owner = getattr(owner, part)
        assert last in {f.name for f in dataclasses.fields(owner)}
    assert lights.POSITION.name in {f.name for f in dataclasses.fields(Light)}
    assert lights.PER_FRAME == (lights.POSITION, lights.SPOT_DIRECTION)


def test_values_come_off_the_scene_light():
    values = {m.name: m.value(LIGHT) for m in lights.MEMBERS if m.source is not None}
    assert values == {"ambient": (0.7, 0.8, 0.9), "diffuse": (0.1, 0.2, 0.3),
                      "specular": (0.4, 0.5, 0.6), "constant": 1.5, "linear": 0.25,
                      "quadratic": 0.125, "cos_cutoff": -1.0, "exponent": 0.0}  # fmt: skip
    spot = {m.name: m.value(SPOT_LIGHT) for m in lights.MEMBERS if m.define == "USE_SPOT"
            and m.source is not None}  # fmt: skip
    assert spot == {"cos_cutoff": math.cos(0.5), "exponent": 4.0}
    with pytest.raises(ValueError, match="set each frame"):
        lights.POSITION.value(LIGHT)


def test_uploaded_replaces_every_table_value_and_nothing_else():
    doubled = lights.uploaded(LIGHT, lambda v: tuple(2 * x for x in v) if isinstance(v, tuple)
                              else 2 * v)  # fmt: skip
    assert doubled.attenuation == Attenuation(3.0, 0.5, 0.25)
    assert doubled.ambient == (1.4, 1.6, 1.8) and doubled.specular == (0.8, 1.0, 1.2)
    assert (doubled.name, doubled.position, doubled.enabled) == (LIGHT.name, LIGHT.position, True)


def _struct_fields(code: str) -> list[tuple[str, str]]:
    body = re.search(r"struct Light \{(.*?)\};", code, re.S).group(1)
    return re.findall(r"^\s*(\w+)\s+(\w+);", body, re.M)


@pytest.mark.parametrize(
    "defines",
    [(), ("USE_SPECULAR",), ("USE_ATTENUATION",), ("USE_SPECULAR", "USE_ATTENUATION")],
)
def test_the_declaration_has_the_members_of_its_defines(defines):
    text = "\n".join(f"#define {name}" for name in defines) + "\n" + lights.declaration()
    defines = dict.fromkeys(defines, "")
    fields = _struct_fields(preprocess(text))
    assert fields == [(m.glsl_type, m.name) for m in lights.members(defines)]
    assert "uniform Light u_lights[NUM_LIGHTS];" in text
    assert lights.uniform_names(2, defines)[: len(fields)] == tuple(
        f"u_lights[0].{name}" for _, name in fields
    )
    assert lights.uniform_names(0, defines) == ()


def test_the_compiled_in_struct_is_the_generated_one():
    key = ProgramKey(num_lights=2, attenuation=True)
    (fragment,) = [s for s in program_sources(key) if s.stage == "fragment"]
    assert lights.CHUNK in fragment.chunks
    assert fragment.chunk_texts[lights.CHUNK] == lights.declaration()
    assert [name for _, name in _struct_fields(preprocess(fragment.text))] == [
        "position", "ambient", "diffuse", "specular", "constant", "linear", "quadratic"
    ]  # fmt: skip
