"""The `output` section (`eggscene.scene.output`): the IEC 61966-2-1 functions, the table's
keys, the file's colours decoded at load, and what the program key makes of it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from eggscene.config.loader import load_scene_text
from eggscene.cpu import formula
from eggscene.errors import SceneError
from eggscene.scene import Output
from eggscene.scene.output import srgb_decode, srgb_encode
from eggscene.shading.assemble import assemble
from eggscene.shading.program import ProgramKey

SCENE = """
output: {OUTPUT}
lighting: {global_ambient: [0.5, 0.5, 0.5]}
materials: {m: {ambient: [0.2, 0.4, 0.6]}}
objects: [{shape: teapot, material: m}]
lights: [{position: [0, 0, 10], diffuse: [0.5, 0.5, 0.5]}]
window: {background: [0.5, 0.25, 0.0]}
"""


def scene(output: str):
    return load_scene_text(SCENE.replace("{OUTPUT}", output), "s.yaml")


@pytest.mark.parametrize(("linear", "encoded"), [
    (0.0, 0.0), (1.0, 1.0), (0.5, 0.7353569830524495), (0.0031308, 0.040449936),
    (0.001, 0.01292), (0.18, 0.4613561295004),
])  # fmt: skip
def test_srgb_encode_is_the_iec_piecewise_function(linear, encoded):
    assert srgb_encode(linear) == pytest.approx(encoded, rel=1e-9, abs=1e-9)
    assert srgb_decode(encoded) == pytest.approx(linear, rel=1e-6, abs=1e-9)
    # not a plain power 2.2: 0.5 would be 0.7297
    assert linear in (0.0, 1.0) or abs(srgb_encode(linear) - linear ** (1 / 2.2)) > 1e-3


def test_the_numpy_encoding_is_the_scalar_one():
    values = np.linspace(0.0, 1.0, 1001)
    got = formula.encode(Output(encoding="srgb"), values)
    assert np.allclose(got, [srgb_encode(v) for v in values], rtol=0, atol=1e-15)
    assert np.array_equal(formula.encode(Output(), values), values)


def test_the_defaults_are_the_exercise():
    s = scene("{}")
    assert s.output == Output("linear", 0.0, "linear")
    assert s.lighting.global_ambient == (0.5, 0.5, 0.5)


def test_srgb_input_colours_are_decoded_once_at_load():
    s = scene("{input_colors: srgb}")
    half = srgb_decode(0.5)
    assert s.lighting.global_ambient == (half,) * 3
    assert s.materials[0].ambient == tuple(srgb_decode(c) for c in (0.2, 0.4, 0.6))
    assert s.lights[0].diffuse == (half,) * 3
    assert s.window.background == (half, srgb_decode(0.25), 0.0)


@pytest.mark.parametrize(("output", "says"), [
    ("{encoding: gamma}", "output.encoding"), ("{exposure: 99}", "output.exposure"),
    ("{input_colours: srgb}", "output.input_colours"),
])  # fmt: skip
def test_bad_output_keys_are_located_errors(output, says):
    with pytest.raises(SceneError, match=says.replace(".", r"\.")):
        scene(output)


def test_the_default_key_has_no_output_defines():
    names = [name for name, _ in ProgramKey().defines()]
    assert not {"OUTPUT_SRGB", "EXPOSURE", "SRGB_SLOPE", "SRGB_LINEAR_LIMIT"} & set(names)


def test_srgb_and_exposure_reach_the_key_and_its_defines():
    key = ProgramKey.for_scene(scene("{encoding: srgb, exposure: -1}"))
    assert (key.encoding, key.exposure) == ("srgb", -1.0)
    defines = dict(key.defines())
    assert defines["EXPOSURE"] == "0.5"
    assert "OUTPUT_SRGB" in defines and float(defines["SRGB_SLOPE"]) == 12.92
    assert float(defines["SRGB_LINEAR_LIMIT"]) == pytest.approx(0.0031308, rel=1e-7)
    assert key != ProgramKey.for_scene(scene("{}"))


def test_the_float_target_stays_linear():
    key = ProgramKey.for_scene(scene("{encoding: srgb}"), clamp_output=False)
    assert key.encoding == "linear"
    assert "OUTPUT_SRGB" not in dict(key.defines())


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_every_shading_encodes_in_the_fragment_stage(shading):
    key = dataclasses.replace(ProgramKey(), shading=shading, encoding="srgb")
    assert "srgb_encode(color)" in assemble(key, "fragment").text
    stage = {"phong": "fragment", "gouraud": "vertex", "flat": "geometry"}[shading]
    assert "*= EXPOSURE" in assemble(key, stage).text
