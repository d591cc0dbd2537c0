"""Program keys, defines and GLSL assembly, as plain strings: no GL here."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest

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
)
from eggscene.shading.assemble import _chunk_file, assemble, chunk_names, program_sources
from eggscene.shading.diagnostics import format_compile_error, preprocess
from eggscene.shading.program import RANGE_LIMIT, ProgramKey, ShaderError, wide_range

SHINY = Material(specular=(1.0, 1.0, 1.0), shininess=20.0)


def scene_with(
    lights: tuple[Light, ...] = (Light("a"),), material: Material = SHINY, **lighting: object
) -> Scene:
    egg = Node("egg", shape=Egg(8), material=material)
    return Scene("t", lighting=Lighting(**lighting), objects=(egg,), lights=lights)


def code_of(key: ProgramKey) -> str:
    """Both stages as the compiler sees them, comments dropped."""
    text = "\n".join(preprocess(s.text) for s in program_sources(key))
    return re.sub(r"//.*", "", text)


# ---- the key -------------------------------------------------------------------------------


def test_key_counts_enabled_lights_only():
    lights = (Light("a"), Light("b", enabled=False), Light("c"))
    assert ProgramKey.for_scene(scene_with(lights)).num_lights == 2
    defines = dict(ProgramKey.for_scene(scene_with(lights)).defines())
    assert defines["NUM_LIGHTS"] == "2"


def test_key_leaves_out_what_the_scene_does_not_use():
    key = ProgramKey.for_scene(scene_with(material=Material()))  # no specular, no emission
    assert (key.specular, key.viewer, key.attenuation, key.emission) == (None, None, False, False)
    code = code_of(key)
    for absent in ("u_ks", "u_shininess", "specular_power(", "attenuation(", "u_ke", "reflect("):
        assert absent not in code
    assert "uniform Light u_lights[NUM_LIGHTS];" in code


def test_key_puts_in_what_the_scene_uses():
    light = Light("a", attenuation=Attenuation(1.0, 0.05, 0.001))
    glowing = replace(SHINY, emission=(0.1, 0.0, 0.0))
    key = ProgramKey.for_scene(scene_with((light,), glowing, attenuate_ambient=True))
    assert (key.specular, key.attenuation, key.attenuate_ambient, key.emission) == (
        "phong",
        True,
        True,
        True,
    )
    code = code_of(key)
    for present in ("u_ks", "specular_power(", "attenuation(", "u_ke", "reflect("):
        assert present in code


def test_no_lights_no_light_code():
    code = code_of(ProgramKey.for_scene(scene_with(())))
    assert "u_lights" not in code and "struct Light" not in code and "for (int i" not in code
    assert "u_global_ambient" in code


# ---- the range of values: caps and scaled distances only where they can act ----------------

BIG = RANGE_LIMIT * 10


@pytest.mark.parametrize(
    "change",
    [
        lambda s: replace(
            s, objects=(replace(s.objects[0], material=Material(diffuse=(BIG, 0, 0))),)
        ),
        lambda s: replace(
            s, objects=(replace(s.objects[0], back_material=Material(ambient=(0, 0, BIG))),)
        ),
        lambda s: replace(s, lights=(Light("a", specular=(0, BIG, 0)),)),
        lambda s: replace(s, lights=(Light("a", ambient=(BIG, BIG, BIG)),)),
        lambda s: replace(s, lighting=Lighting(global_ambient=(BIG, 0, 0))),
        lambda s: replace(
            s, objects=(replace(s.objects[0], material=Material(emission=(BIG, 0, 0))),)
        ),
        lambda s: replace(s, lights=(Light("a", position=(0.0, BIG, 0.0)),)),
        lambda s: replace(s, lights=(Light("a", orbit=Orbit(radius=BIG)),)),
        lambda s: replace(s, lights=(Light("a", orbit=Orbit(radius=1.0, center=(BIG, 0, 0))),)),
        lambda s: replace(s, camera=Camera(eye=(0.0, 0.0, BIG))),
        lambda s: replace(s, camera=Camera(target=(BIG, 0.0, 0.0))),
        lambda s: replace(s, camera=Camera(far=BIG)),
        lambda s: replace(s, camera=Camera(far=RANGE_LIMIT / 10, fov_y=3.1415)),  # tan: 1e4
        lambda s: replace(s, camera=Camera(near=1e-12)),
    ],
    ids=[
        "material",
        "back material",
        "light specular",
        "light ambient",
        "global ambient",
        "emission",
        "light position",
        "orbit radius",
        "orbit centre",
        "eye",
        "target",
        "far",
        "wide fov",
        "near",
    ],
)
def test_values_that_may_overflow_float32_make_the_program_wide_range(change):
    # Beyond 1e12 a colour product, or a squared distance, may leave float32: the program
    # then caps its products and scales its distances (WIDE_RANGE); below, it needs neither.
    plain = scene_with()
    assert not wide_range(plain) and "WIDE_RANGE" not in dict(ProgramKey.for_scene(plain).defines())
    scene = change(plain)
    assert wide_range(scene)
    key = ProgramKey.for_scene(scene)
    assert key.wide_range and "WIDE_RANGE" in dict(key.defines())


def test_values_at_the_limit_stay_in_range():
    at = RANGE_LIMIT
    material = Material(ambient=(at, at, at), diffuse=(at, 0, 0), specular=(0, 0, at))
    light = Light("a", diffuse=(at, at, at), orbit=Orbit(radius=at / 2, center=(at / 2, 0, 0)))
    scene = replace(scene_with((light,), material), camera=Camera(near=1e-11, far=at))
    assert not ProgramKey.for_scene(scene).wide_range


def test_a_disabled_light_or_an_unused_material_does_not_widen():
    far = Light("far", position=(BIG, 0.0, 0.0), enabled=False)
    scene = replace(
        scene_with((Light("a"), far)), materials=(Material("spare", diffuse=(BIG,) * 3),)
    )
    assert not ProgramKey.for_scene(scene).wide_range


def test_wide_range_code_caps_and_scales_and_the_plain_code_does_not():
    plain = code_of(ProgramKey(num_lights=2, attenuation=True))
    wide = code_of(ProgramKey(num_lights=2, attenuation=True, wide_range=True))
    assert "capped(" not in plain[plain.index("vec3 shade(") :]
    assert "inversesqrt" in plain
    assert wide[wide.index("vec3 shade(") :].count("capped(") == 3
    assert "inversesqrt" not in wide
    assert ProgramKey(num_lights=0, wide_range=True) == ProgramKey(num_lights=0)


def test_shipped_scenes_get_the_plain_program():
    from pathlib import Path

    from eggscene import load_scene

    root = Path(__file__).resolve().parents[2] / "scenes"
    for path in sorted(root.glob("*.yaml")):
        assert not ProgramKey.for_scene(load_scene(path)).wide_range, path.name


def test_blinn_and_infinite_viewer_defines():
    key = ProgramKey.for_scene(scene_with(model="blinn", viewer="infinite"))
    names = {name for name, _ in key.defines()}
    assert {"SPECULAR_BLINN", "VIEWER_INFINITE"} <= names
    code = code_of(key)
    assert "safe_normalize(l + v)" in code and "reflect(" not in code
    assert "vec3(0.0, 0.0, 1.0)" in code and "safe_normalize(-p)" not in code


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_shading_defines_choose_the_stage_that_lights(shading):
    # phong per fragment, gouraud per vertex, flat once per triangle in a geometry stage
    # that only the flat program has.
    key = ProgramKey(shading=shading)
    code = {source.stage: preprocess(source.text) for source in program_sources(key)}
    assert tuple(code) == key.stages
    assert ("geometry" in code) == (shading == "flat")
    assert ("shade(p.xyz, n, front_material())" in code["vertex"]) == (shading == "gouraud")
    assert ("shade(v_position, n, front_material())" in code["fragment"]) == (shading == "phong")
    assert ("shade(" in code["fragment"]) == (shading == "phong")
    if shading == "flat":
        assert "shade((a + b + c) / 3.0, n, front_material())" in code["geometry"]
        assert "flat out vec3 g_color;" in code["geometry"]
        assert "flat in vec3 g_color;" in code["fragment"]


def test_geometry_stage_only_in_the_flat_program():
    with pytest.raises(ValueError, match="stage 'geometry': the phong shading program's stages"):
        assemble(ProgramKey(shading="phong"), "geometry")
    source = assemble(ProgramKey(shading="flat", num_lights=2), "geometry")
    lines = source.text.split("\n")
    assert lines[:3] == ["#version 330 core", "#define NUM_LIGHTS 2", "#define SHADING_FLAT"]
    assert source.chunks[0] == "lit_geometry"
    assert {"safe_math", "material_pars", "lights_pars", "lighting", "face_normal"} <= set(
        source.chunks
    )


def test_equal_scenes_equal_keys_and_normalisation():
    a = ProgramKey.for_scene(scene_with((Light("a", diffuse=(1, 0, 0)),)))
    b = ProgramKey.for_scene(scene_with((Light("b", position=(1.0, 2.0, 3.0)),)))
    assert a == b and hash(a) == hash(b)
    # Without specular the model and viewer cannot matter; without attenuation neither can
    # attenuate_ambient: such keys are equal.
    dull = Material()
    assert ProgramKey.for_scene(scene_with(material=dull, model="blinn")) == ProgramKey.for_scene(
        scene_with(material=dull, viewer="infinite", attenuate_ambient=True)
    )
    assert ProgramKey(num_lights=1) != ProgramKey(num_lights=2)


def test_key_rejects_bad_values():
    with pytest.raises(ValueError, match="between 0 and 8"):
        ProgramKey(num_lights=9)
    with pytest.raises(ValueError, match="shading"):
        ProgramKey(shading="toon")


# ---- assembly ------------------------------------------------------------------------------


def test_defines_right_after_version_then_line():
    source = assemble(ProgramKey(num_lights=3, attenuation=True), "fragment")
    lines = source.text.split("\n")
    assert lines[0] == "#version 330 core"
    defines = ProgramKey(num_lights=3, attenuation=True).defines()
    assert lines[1 : 1 + len(defines)] == [f"#define {n} {v}".rstrip() for n, v in defines]
    assert lines[1] == "#define NUM_LIGHTS 3"
    # Then #line: the entry chunk's second line is line 2 of source string 1.
    assert lines[1 + len(defines)] == "#line 2 1"
    assert source.chunks[0] == "lit_fragment"


def test_includes_resolved_with_line_directives():
    source = assemble(ProgramKey(), "fragment")
    assert "#include" not in source.text.replace("// #include", "")
    # The chunks are included inside an #if that gouraud and flat shading leave out:
    # included textually, compiled out by the defines.
    assert set(source.chunks) == {
        "lit_fragment",
        "safe_math",
        "material_pars",
        "material_uniforms",  # generated (eggscene.shading.materials)
        "lights_pars",
        "light_uniforms",  # generated (eggscene.shading.lights)
        "lighting",
        "formula",  # the formula's text, att and the unlit terms
        "output_encoding",  # inside #if defined(OUTPUT_SRGB)
    }
    lines = source.text.split("\n")
    for number, name in enumerate(source.chunks, start=1):
        if name != "lit_fragment":
            start = lines.index(f"#line 1 {number}")
            first = _chunk_file(name).split("\n")[0]
            assert lines[start + 1] == first
    # origins map every line back to its chunk and line.
    for text, origin in zip(lines, source.origins, strict=True):
        if origin is not None:
            name, line = origin
            assert _chunk_file(name).split("\n")[line - 1] == text or text.startswith("//")


def test_each_chunk_included_once_per_stage():
    chunks = {"lit_fragment": _chunk_file("lit_fragment") + "\n#include <safe_math>\n"}
    source = assemble(ProgramKey(), "fragment", chunks)
    assert source.text.count("vec3 safe_normalize(vec3 v)") == 1
    assert "// #include <safe_math>: already included" in source.text


def test_unknown_include_names_the_chunk_and_line():
    broken = _chunk_file("lighting").replace(
        "vec3 shade(", "#include <no_such_chunk>\nvec3 shade(", 1
    )
    line = broken.split("\n").index("#include <no_such_chunk>") + 1
    with pytest.raises(ShaderError) as error:
        assemble(ProgramKey(), "fragment", {"lighting": broken})
    message = str(error.value)
    assert message.startswith(f"lighting.glsl:{line}: #include <no_such_chunk>")
    assert "no chunk named 'no_such_chunk'" in message and "safe_math" in message


def test_include_cycle_is_an_error():
    chunks = {"a": "#include <b>", "b": "#include <a>"}
    chunks["lighting"] = "#include <a>\n" + _chunk_file("lighting")
    with pytest.raises(ShaderError, match="include cycle lit_fragment -> lighting -> a -> b -> a"):
        assemble(ProgramKey(), "fragment", chunks)


def test_version_only_in_the_entry_chunk():
    with pytest.raises(ShaderError, match="lighting.glsl:1: #version"):
        assemble(ProgramKey(), "fragment", {"lighting": "#version 330 core\n"})
    with pytest.raises(ShaderError, match="must start with #version"):
        assemble(ProgramKey(), "vertex", {"lit_vertex": "void main() {}"})


def test_shipped_chunks():
    assert {"lit_vertex", "lit_fragment", "lighting", "safe_math"} <= set(chunk_names())


# ---- compile errors ------------------------------------------------------------------------


def broken_lighting() -> tuple[dict[str, str], int]:
    text = _chunk_file("lighting").replace("vec3 color = unlit(", "vec3 color = u_nope(", 1)
    return {"lighting": text}, text.split("\n").index("    vec3 color = u_nope(m, p, n);") + 1


def test_compile_error_from_a_physical_line_number():
    chunks, fault = broken_lighting()
    source = assemble(ProgramKey(), "fragment", chunks)
    physical = source.origins.index(("lighting", fault)) + 1
    log = f"0:{physical}(18): error: `u_nope' undeclared\n"  # Mesa, for flat_text
    message = format_compile_error(source, log)
    assert f"lighting.glsl:{fault}: 0:{physical}(18): error: `u_nope' undeclared" in message
    assert f"> {fault} |     vec3 color = u_nope(m, p, n);" in message
    for i in range(fault - 3, fault + 4):
        assert re.search(rf"^\s+[> ] {i} \| ", message, re.M), i


@pytest.mark.parametrize(
    "log",
    [
        '{n}({line}) : error C1008: undefined variable "u_nope"',  # NVIDIA
        "ERROR: {n}:{line}: 'u_nope' : undeclared identifier",  # AMD, Intel, Apple
    ],
)
def test_compile_error_from_a_line_directive_source_number(log):
    chunks, fault = broken_lighting()
    source = assemble(ProgramKey(), "fragment", chunks)
    number = source.chunks.index("lighting") + 1
    message = format_compile_error(source, log.format(n=number, line=fault))
    assert f"lighting.glsl:{fault}:" in message
    assert f"> {fault} |     vec3 color = u_nope" in message


def test_compile_error_in_the_geometry_stage_names_its_chunk():
    text = _chunk_file("face_normal").replace("cross(scaled(b - a)", "cross(scaled(b - q)", 1)
    fault = next(i for i, line in enumerate(text.split("\n"), 1) if "b - q" in line)
    source = assemble(ProgramKey(shading="flat"), "geometry", {"face_normal": text})
    physical = source.origins.index(("face_normal", fault)) + 1
    message = format_compile_error(source, f"0:{physical}(35): error: `q' undeclared")
    assert message.startswith("GLSL compile error in the geometry stage:")
    assert f"face_normal.glsl:{fault}: 0:{physical}(35)" in message
    assert f"> {fault} |     return safe_normalize(cross(scaled(b - q)" in message


def test_flat_text_keeps_physical_lines():
    source = assemble(ProgramKey(), "vertex")
    flat = source.flat_text.split("\n")
    assert len(flat) == len(source.text.split("\n"))
    assert not any(line.startswith("#line") for line in flat)


def test_unlocated_log_lines_are_kept():
    source = assemble(ProgramKey(), "vertex")
    assert "internal compiler error" in format_compile_error(source, "internal compiler error")


# ---- preprocess ----------------------------------------------------------------------------


def test_preprocess_conditionals():
    text = "\n".join([
        "#define A", "#define N 2",
        "#if defined(A) && N > 1", "yes1", "#else", "no1", "#endif",
        "#ifdef B", "no2", "#elif N == 2", "yes2", "#else", "no3", "#endif",
        "#ifndef B", "#if !defined A || N < 0", "no4", "#endif", "yes3", "#endif",
    ])  # fmt: skip
    kept = preprocess(text).split()
    assert [w for w in kept if w.startswith(("yes", "no"))] == ["yes1", "yes2", "yes3"]


# ---- uniforms ------------------------------------------------------------------------------


def test_uniforms_follow_the_key():
    base = set(ProgramKey(specular=None).uniforms())
    assert "u_ks" not in base and "u_shininess" not in base and "u_ke" not in base
    assert {"u_model_view", "u_projection", "u_normal_matrix", "u_ka", "u_kd"} <= base
    specular = set(ProgramKey(specular="blinn").uniforms()) - base
    assert {"u_ks", "u_shininess"} <= specular
    assert "u_ke" in set(ProgramKey(emission=True).uniforms()) - base
    attenuated = set(ProgramKey(specular=None, attenuation=True).uniforms()) - base
    assert attenuated == {"u_lights[0].constant", "u_lights[0].linear", "u_lights[0].quadratic"}
    two = ProgramKey(num_lights=2, specular="phong").uniforms()
    for i in (0, 1):
        for member in ("position", "ambient", "diffuse", "specular"):
            assert f"u_lights[{i}].{member}" in two
    assert not [name for name in two if name.endswith((".constant", ".linear", ".quadratic"))]
    assert "u_normal_matrix" not in ProgramKey(shading="flat").uniforms()  # face normals
    dark = set(ProgramKey(num_lights=0, emission=True).uniforms())
    assert dark == {"u_model_view", "u_projection", "u_ka", "u_global_ambient", "u_ke"}


def _base(uniform: str) -> str:
    """`u_x` of `u_x`, `u_x[2]` and `u_x[2].member`."""
    return re.split(r"[\[.]", uniform, maxsplit=1)[0]


KEYS = [
    ProgramKey(num_lights=n, shading=s, specular=m, attenuation=a, emission=e)
    for n in (0, 1, 3)
    for s in ("phong", "gouraud", "flat")
    for m in (None, "phong")
    for a in (False, True)
    for e in (False, True)
]


@pytest.mark.parametrize("key", sorted(set(KEYS), key=repr), ids=repr)
def test_each_expected_uniform_is_declared_and_used(key):
    # The GL test (tests/gl/test_lit_program.py) holds the linked program to the same list; this
    # one needs no driver: the compiled-in text declares each uniform and reads it.
    code = code_of(key)
    declared = set(re.findall(r"^\s*uniform\s+\w+\s+(\w+)", code, re.M))
    expected = {_base(name) for name in key.uniforms()}
    assert expected <= declared
    for name in expected:
        uses = re.findall(rf"\b{name}\b", code)
        assert len(uses) >= 2, f"{name} is declared but never read"
    # a light's field: declared in the struct (as compiled in) and read off a Light
    struct = re.search(r"struct Light \{(.*?)\};", code, re.S)
    fields = {name.rpartition(".")[2] for name in key.uniforms() if "." in name}
    assert (struct is not None) == bool(fields)
    if struct is not None:
        assert set(re.findall(r"^\s*\w+\s+(\w+);", struct.group(1), re.M)) == fields
        rest = code.replace(struct.group(0), "")
        for field in fields:
            assert re.search(rf"\.{field}\b", rest), f"the light's {field} is never read"
