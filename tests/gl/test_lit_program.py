"""Lit programs on the driver: each key's program has exactly the uniforms the key says, and a
uniform the key expects but the linked program lacks is a ShaderError naming it."""

from __future__ import annotations

import pytest

from eggscene.shading.assemble import _chunk_file
from eggscene.shading.program import ProgramKey, ShaderError

program = pytest.importorskip(
    "eggscene.gl.program", reason="pyglet's OpenGL (EGL) cannot be loaded here"
)

# Every option on and off at least once, with each shading mode and 0, 1 and 2 lights.
FEATURES = [
    {"specular": None},
    {"specular": "phong", "viewer": "local", "attenuation": True, "emission": True},
    {"specular": "blinn", "viewer": "infinite", "attenuation": True, "attenuate_ambient": True},
    {"specular": "phong", "viewer": "infinite", "clamp_output": False},
    {"specular": "phong", "viewer": "local", "attenuation": True, "wide_range": True},
    {"specular": None, "emission": True, "wide_range": True},
]
KEYS = [
    ProgramKey(num_lights=n, shading=shading, **features)
    for shading in ("phong", "gouraud", "flat")
    for n in (0, 1, 2)
    for features in FEATURES
]


@pytest.mark.parametrize("key", sorted(set(KEYS), key=repr), ids=repr)
def test_the_program_has_exactly_the_keys_uniforms(gl_context, key):
    # More would be a uniform the renderer never sets; fewer is refused by compile itself.
    lit = program.LitProgram(key)
    try:
        assert program.active_uniforms(lit.program.id) == set(key.uniforms())
        assert all(location >= 0 for location in lit.locations.values())
    finally:
        lit.delete()


@pytest.mark.parametrize(
    ("key", "chunk", "old", "new", "uniform"),
    [
        (ProgramKey(), "formula", "vec3 color = m.ka * u_global_ambient;",
         "vec3 color = u_ka;", "u_global_ambient"),
        (ProgramKey(emission=True), "formula", "color += m.ke;", "", "u_ke"),
        (ProgramKey(shading="gouraud"), "lit_vertex",
         "vec3 n = safe_normalize(u_normal_matrix * a_normal);", "vec3 n = a_normal;",
         "u_normal_matrix"),
    ],
    ids=["u_global_ambient", "u_ke", "u_normal_matrix"],
)  # fmt: skip
def test_an_expected_uniform_the_program_lacks_is_an_error_naming_it(
    gl_context, key, chunk, old, new, uniform
):
    text = _chunk_file(chunk)
    assert old in text
    with pytest.raises(ShaderError) as error:
        program.LitProgram(key, {chunk: text.replace(old, new)})
    message = str(error.value)
    assert f"no active uniform {uniform}:" in message
    assert "may have been optimised out by the driver" in message


def test_an_overlay_style_program_checks_its_uniforms_too(gl_context):
    vertex = (
        "#version 330 core\nuniform float u_used;\nuniform float u_unused;\n"
        "void main() { gl_Position = vec4(u_used); }\n"
    )
    fragment = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
    sources = (
        program.inline_source("probe_vertex", "vertex", vertex),
        program.inline_source("probe_fragment", "fragment", fragment),
    )
    ok = program.Program(sources, ["u_used"])
    assert ok.locations["u_used"] >= 0
    ok.delete()
    with pytest.raises(ShaderError, match="no active uniform u_unused:"):
        program.Program(sources, ["u_used", "u_unused"])
