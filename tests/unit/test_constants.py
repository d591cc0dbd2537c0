"""The constants Python and the GLSL share: one value each, emitted as #defines that parse to
the same float32, and written nowhere else."""

from __future__ import annotations

import re

import numpy as np
import pytest

from eggscene.cpu import formula
from eggscene.shading import constants, uploads
from eggscene.shading.assemble import CHUNK_DIR, program_sources
from eggscene.shading.program import ProgramKey

# GLSL 3.30's floating-constant, without a suffix
GLSL_FLOAT = re.compile(r"^-?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?$")


def test_the_values():
    assert constants.FLOAT32_MAX == float(np.finfo(np.float32).max)
    assert constants.GOURAUD_VERTEX_MAX == 2.0**100
    assert constants.MIN_ATTENUATION_DENOMINATOR == 1e-6
    # one place: the upload policy and the CPU reference use these very objects
    assert uploads.FLOAT32_MAX is constants.FLOAT32_MAX
    assert formula.MIN_ATTENUATION_DENOMINATOR is constants.MIN_ATTENUATION_DENOMINATOR


KEYS = [ProgramKey(), ProgramKey(shading="flat", attenuation=True),
        ProgramKey(num_lights=0, shading="gouraud")]  # fmt: skip


@pytest.mark.parametrize("key", KEYS, ids=repr)
def test_every_stage_defines_them_as_the_same_float32(key):
    for source in program_sources(key):
        defined = dict(re.findall(r"^#define (\w+) ?(.*)$", source.text, re.M))
        for name, value in constants.SHARED.items():
            literal = defined[name]
            assert GLSL_FLOAT.match(literal), (name, literal)
            assert np.float32(literal) == np.float32(value), (name, literal)
            assert abs(float(literal)) <= constants.FLOAT32_MAX  # never read as inf


def test_no_chunk_writes_them_itself():
    for path in CHUNK_DIR.glob("*.glsl"):
        code = re.sub(r"//.*", "", path.read_text())
        for name in constants.SHARED:
            assert not re.search(rf"(const\s+float|#\s*define)\s+{name}\b", code), (path, name)
        for literal in ("3.40282347e38", "3.4028235e38", "1.2676506e30", "1e-6"):
            assert literal not in code, (path, literal)


def test_glsl_float_round_trips_through_float32():
    rng = np.random.default_rng(7)
    values = np.concatenate([
        rng.standard_normal(2000) * 10.0 ** rng.integers(-37, 38, 2000),
        [0.0, 1.0, -1.0, 0.1, 1e-6, 2.0**100, 65504.0, 1e38, float(np.finfo(np.float32).max),
         float(np.finfo(np.float32).tiny)],
    ])  # fmt: skip
    for value in values:
        text = constants.glsl_float(float(value))
        assert GLSL_FLOAT.match(text), text
        assert np.float32(text) == np.float32(value), (value, text)
    assert constants.glsl_float(1.0) == "1.0"  # not the int 1
    assert constants.glsl_float(1e-6) == "1e-6"  # the shortest that rounds back
    with pytest.raises((OverflowError, ValueError)):
        constants.glsl_float(1e39)
