"""The program for directional and spot lights and two-sided lighting: specialised, so that a
scene without them gets none of their code (`eggscene shader` shows it). No GL here."""

from __future__ import annotations

import re

import pytest

from eggscene.scene import Egg, Light, Material, Node, Scene
from eggscene.scene.light import Spot
from eggscene.scene.lighting import Lighting
from eggscene.shading.assemble import program_sources
from eggscene.shading.diagnostics import preprocess
from eggscene.shading.program import ProgramKey

POINT = Light("point", position=(0, 5, 5))
SUN = Light("sun", type="directional", position=None, direction=(0, -1, 0))
LAMP = Light("lamp", type="spot", position=(0, 8, 0), spot=Spot(cutoff=0.4, exponent=8))
RED = Material(diffuse=(1, 0, 0))


def scene(*lights: Light, two_sided: bool = False, back: Material | None = None) -> Scene:
    node = Node("egg", Egg(16), Material(specular=(0, 0, 0)), back_material=back)
    return Scene("t", lighting=Lighting(two_sided=two_sided), objects=(node,), lights=lights)


def code(key: ProgramKey) -> str:
    """The program's GLSL as the driver compiles it, without comments."""
    text = "\n".join(preprocess(s.text) for s in program_sources(key))
    return re.sub(r"//.*", "", text)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_a_point_light_scene_has_no_directional_spot_or_two_sided_code(shading):
    key = ProgramKey.for_scene(scene(POINT))
    key = ProgramKey(**{**key.__dict__, "shading": shading})
    text = code(key)
    assert (key.directional, key.spot, key.two_sided) == (False, False, False)
    for word in ("spot", "position.w", "back", "gl_FrontFacing", "cos_cutoff", "exponent"):
        assert word not in text
    assert not any("spot" in u or "back" in u for u in key.uniforms())


def test_each_feature_brings_its_own_code_and_uniforms():
    key = ProgramKey.for_scene(scene(POINT, SUN, LAMP, two_sided=True, back=RED))
    assert (key.directional, key.spot, key.two_sided) == (True, True, True)
    defines = dict(key.defines())
    assert {"USE_DIRECTIONAL", "USE_SPOT", "TWO_SIDED"} <= defines.keys()
    text = code(key)
    assert "position.w == 0.0" in text and "spot_factor" in text and "gl_FrontFacing" in text
    uniforms = key.uniforms()
    for i in range(3):
        for member in ("position", "spot_direction", "cos_cutoff", "exponent"):
            assert f"u_lights[{i}].{member}" in uniforms
    assert {"u_back_ka", "u_back_kd"} <= set(uniforms)


def test_only_the_features_used():
    assert ProgramKey.for_scene(scene(SUN)).spot is False
    assert ProgramKey.for_scene(scene(LAMP)).directional is False
    assert ProgramKey.for_scene(scene(LAMP, two_sided=True)).two_sided is True
    # the back material's specular counts only with two_sided
    shiny = Material(specular=(1, 1, 1))
    assert ProgramKey.for_scene(scene(POINT, back=shiny)).specular is None
    assert ProgramKey.for_scene(scene(POINT, two_sided=True, back=shiny)).specular == "phong"
