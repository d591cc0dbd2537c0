"""The student's `light_term` in the program (`ProgramKey.function`), as plain strings: no GL."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggscene.config.loader import load_scene_text
from eggscene.errors import SceneError
from eggscene.scene import Egg, Light, Lighting, Material, Node, Scene
from eggscene.shading import lights, materials
from eggscene.shading.assemble import program_sources
from eggscene.shading.diagnostics import brief_compile_error, format_compile_error
from eggscene.shading.program import FUNCTION_CHUNK, USER_FUNCTION, ProgramKey, ShaderError

TERM = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n" \
       "    return m.kd;\n}\n"


def test_a_function_turns_every_member_on_whatever_the_scene_leaves_out() -> None:
    key = ProgramKey(num_lights=1, specular=None, function=("my.glsl", TERM))
    defines = dict(key.defines())
    assert USER_FUNCTION in defines
    assert lights.members(defines) == lights.MEMBERS
    assert materials.members(defines) == materials.MEMBERS


def test_without_a_function_the_key_and_its_text_are_todays() -> None:
    plain = ProgramKey(num_lights=2, specular=None)
    assert USER_FUNCTION not in dict(plain.defines())
    for source in program_sources(plain):
        assert "light_term" not in source.text
        assert "shade(" in source.text or source.stage != "fragment"


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_the_function_replaces_the_built_in_term_in_the_stage_that_lights(shading: str) -> None:
    key = ProgramKey(num_lights=1, shading=shading, function=("my.glsl", TERM))
    sources = program_sources(key)
    stage = {"phong": "fragment", "gouraud": "vertex", "flat": "geometry"}[shading]
    source = next(s for s in sources if s.stage == stage)  # the stage that lights
    assert FUNCTION_CHUNK in source.chunks and "lighting_function" in source.chunks
    assert all("lighting" not in s.chunks for s in sources)
    number = source.chunks.index(FUNCTION_CHUNK) + 1
    assert f"#line 1 {number}\n{TERM.splitlines()[0]}" in source.text  # numbered as the file


def test_a_compile_error_is_located_in_the_students_file() -> None:
    key = ProgramKey(num_lights=1, function=("my_light.glsl", TERM))
    source = next(s for s in program_sources(key) if s.stage == "fragment")
    physical = source.origins.index((FUNCTION_CHUNK, 3)) + 1
    message = format_compile_error(source, f"0:{physical}(5): error: `x' undeclared")
    assert f"my_light.glsl:3: 0:{physical}(5): error" in message
    assert ">  3 |     return m.kd;" in message.replace("> 3", ">  3")


def test_the_windows_brief_error_keeps_the_first_messages_with_their_marked_line() -> None:
    key = ProgramKey(num_lights=1, function=("my_light.glsl", TERM))
    source = next(s for s in program_sources(key) if s.stage == "fragment")
    physical = source.origins.index((FUNCTION_CHUNK, 3)) + 1
    log = "\n".join(f"0:{physical}({c}): error: message {c}" for c in (5, 9, 12))
    full = "scene.yaml: " + format_compile_error(source, log)
    assert brief_compile_error(full, errors=1).split("\n") == [
        "scene.yaml: GLSL compile error in the fragment stage:",
        "my_light.glsl:3: error: message 5",  # the assembled stage's 0:N(5) left out
        "  > 3 |     return m.kd;",
        "(2 more from the compiler: see the terminal)",
    ]
    assert brief_compile_error(full, errors=3).count("  > 3 |") == 3
    assert brief_compile_error("scene.yaml:3:5: lights[0].colr: unknown key") == \
        "scene.yaml:3:5: lights[0].colr: unknown key"  # not a compile error: as it is


@pytest.mark.parametrize("text", ["#version 330 core\n" + TERM, "#include <lighting>\n" + TERM])
def test_version_and_include_are_refused_in_the_students_file(text: str) -> None:
    key = ProgramKey(num_lights=1, function=("my_light.glsl", text))
    with pytest.raises(ShaderError, match=r"my_light\.glsl:1: #"):
        program_sources(key)


def test_a_function_key_requires_only_the_matrices_and_offers_the_rest() -> None:
    key = ProgramKey(num_lights=2, function=("my.glsl", TERM))
    assert key.uniforms() == ("u_model_view", "u_projection")
    assert "u_lights[1].exponent" in key.optional_uniforms()
    assert "u_ke" in key.optional_uniforms()
    assert ProgramKey(num_lights=2).optional_uniforms() == ()


def test_for_scene_reads_the_scenes_function(tmp_path: Path) -> None:
    (tmp_path / "mine.glsl").write_text(TERM)
    scene = Scene("t", lighting=Lighting(function=str(tmp_path / "mine.glsl"),
                                         function_source=TERM),
                  objects=(Node("egg", shape=Egg(8), material=Material()),),
                  lights=(Light("a"),))  # fmt: skip
    assert ProgramKey.for_scene(scene).function == ("mine.glsl", TERM)


YAML = """
objects: [{name: egg, shape: egg}]
lights: [{name: a}]
lighting: {function: %s}
"""


def test_the_scene_reads_the_file_relative_to_its_folder(tmp_path: Path) -> None:
    (tmp_path / "mine.glsl").write_text(TERM)
    scene = load_scene_text(YAML % "mine.glsl", source=tmp_path / "s.yaml")
    assert scene.lighting.function == str(tmp_path / "mine.glsl")
    assert scene.lighting.function_source == TERM


@pytest.mark.parametrize("make", ["missing", "directory"])
def test_a_missing_or_unreadable_file_is_a_located_error(tmp_path: Path, make: str) -> None:
    if make == "directory":
        (tmp_path / "mine.glsl").mkdir()
    with pytest.raises(SceneError, match=r"lighting\.function: (no such file|is a directory)"):
        load_scene_text(YAML % "mine.glsl", source=tmp_path / "s.yaml")


@pytest.mark.parametrize(("text", "says"), [
    ("vec3 light_term(vec3 P, vec3 N)\n{\n    return N;\n}\n",
     r"mine\.glsl:1: no function vec3 light_term\(Light light"),
    ("uniform vec3 u_mine;\n" + TERM, r"mine\.glsl:1: uniform is not allowed"),
    (TERM + "#version 330 core\n", r"mine\.glsl:5: #\s*version is not allowed"),
])
def test_check_reports_a_file_that_cannot_be_the_function(tmp_path: Path, text, says) -> None:
    (tmp_path / "mine.glsl").write_text(text)
    with pytest.raises(SceneError, match=says):
        load_scene_text(YAML % "mine.glsl", source=tmp_path / "s.yaml")


def test_a_path_out_of_the_scenes_folder_is_read_as_any_other(tmp_path: Path) -> None:
    """`../shared/mine.glsl` and an absolute path are the author's own files (a scene is not a
    student's input: `grade` takes the .glsl files alone); each is read through the one
    bounded, regular-file-only reader."""
    (tmp_path / "shared").mkdir()
    (tmp_path / "shared" / "mine.glsl").write_text(TERM)
    (tmp_path / "scene").mkdir()
    scene = load_scene_text(YAML % "../shared/mine.glsl", source=tmp_path / "scene" / "s.yaml")
    assert scene.lighting.function == str(tmp_path / "shared" / "mine.glsl")
    assert scene.lighting.function_source == TERM


@pytest.mark.parametrize(("path", "says"), [
    ("/dev/zero", r"lighting\.function: is a character device, not a GLSL file"),
    ("/proc/self/environ", r"lighting\.function: environ:1: no function vec3 light_term"),
])
def test_a_device_or_a_system_file_is_a_located_error(tmp_path: Path, path: str, says) -> None:
    with pytest.raises(SceneError, match=says) as raised:
        load_scene_text(YAML % path, source=tmp_path / "s.yaml")
    assert "PATH=" not in str(raised.value)  # nothing of the file's text is shown
