"""The lighting formula written once (`eggscene.scene.formula`): the format reference is
generated with it, and the CPU reference's docstring, the GLSL's header and the README hold
the same text. No GL here."""

from __future__ import annotations

import textwrap
from pathlib import Path

from eggscene.config.markdown import markdown
from eggscene.cpu import formula as cpu_formula
from eggscene.scene.formula import FORMULA, attenuation
from eggscene.shading.assemble import CHUNK_DIR

ROOT = Path(__file__).resolve().parents[2]
INDENTED = textwrap.indent(FORMULA, "    ")


def test_the_format_reference_has_the_formula():
    assert INDENTED in markdown()
    assert INDENTED in (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8")


def test_the_cpu_references_docstring_has_the_formula():
    assert INDENTED in cpu_formula.__doc__


def test_the_glsl_header_has_the_formula():
    header = "\n".join(f"//   {line}" for line in FORMULA.splitlines())
    assert header in (CHUNK_DIR / "lighting.glsl").read_text(encoding="utf-8")


def test_the_readme_has_the_formula():
    assert INDENTED in (ROOT / "README.md").read_text(encoding="utf-8")


def test_every_line_fits_each_place():
    # 100 columns (ruff's, and the GLSL's) less the widest prefix, "//   "
    assert all(len(line) <= 95 for line in FORMULA.splitlines())


def test_attenuation_takes_names_or_numbers():
    assert attenuation() == "1 / (constant + linear*d + quadratic*d^2)"
    assert attenuation("1", "0.05", "0.001", "7.2") == "1 / (1 + 0.05*7.2 + 0.001*7.2^2)"
    assert f"att = {attenuation()}" in FORMULA
