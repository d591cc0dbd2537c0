"""The lighting formula written once (`eggscene.scene.formula`): the format reference, the
CPU reference's docstring, the GLSL's header and the README's block are generated from it,
and no other copy exists. No GL here."""

from __future__ import annotations

import textwrap
from pathlib import Path

from eggscene.config.markdown import markdown
from eggscene.cpu import formula as cpu_formula
from eggscene.scene.formula import FORMULA
from eggscene.scene.light import attenuation
from eggscene.shading.assemble import CHUNK_DIR, FORMULA_CHUNK, formula_comment, program_sources
from eggscene.shading.program import ProgramKey
from tools import docs

ROOT = Path(__file__).resolve().parents[2]
INDENTED = textwrap.indent(FORMULA, "    ")


def test_the_format_reference_has_the_formula():
    assert INDENTED in markdown()
    assert INDENTED in (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8")


def test_the_cpu_references_docstring_has_the_formula():
    assert INDENTED in cpu_formula.__doc__


def test_the_glsl_header_is_generated_from_the_formula():
    header = "\n".join(f"//   {line}" for line in FORMULA.splitlines())
    assert header in formula_comment()
    text = (CHUNK_DIR / "lighting.glsl").read_text(encoding="utf-8")
    assert f"\n#include <{FORMULA_CHUNK}>\n" in text
    assert any(header in source.text for source in program_sources(ProgramKey()))


def test_no_chunk_holds_a_copy_of_the_formula():
    att_line = f"att = {attenuation()}"
    for path in CHUNK_DIR.glob("*.glsl"):
        assert att_line not in path.read_text(encoding="utf-8"), path.name


def test_the_readmes_block_is_the_formula():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert docs.readme_formula_block() in text
    assert text.count(INDENTED) == 1, "one copy, between the markers"
    assert docs.readme(text) == text


def test_every_generated_file_is_current():
    assert docs.main(["--check"]) == 0, "run: python -m tools.docs"


def test_every_line_fits_each_place():
    # 100 columns (ruff's, and the GLSL's) less the widest prefix, "//   "
    assert all(len(line) <= 95 for line in FORMULA.splitlines())


def test_attenuation_takes_names_or_numbers():
    assert attenuation() == "1 / (constant + linear*d + quadratic*d^2)"
    numbers = {"constant": "1", "linear": "0.05", "quadratic": "0.001"}
    assert attenuation(numbers, "7.2") == "1 / (1 + 0.05*7.2 + 0.001*7.2^2)"
    assert f"att = {attenuation()}" in FORMULA
