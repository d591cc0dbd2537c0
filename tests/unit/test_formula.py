"""The lighting formula written once, atop `shading/glsl/formula.glsl` (read by
`eggscene.scene.formula`): the format reference, the CPU reference's docstring and the
README's block are generated from it, every program's source carries it, and no other copy
exists. No GL here."""

from __future__ import annotations

import textwrap
from pathlib import Path

from eggscene.config.markdown import markdown
from eggscene.cpu import formula as cpu_formula
from eggscene.scene import formula
from eggscene.scene.formula import FORMULA, attenuation
from eggscene.shading.assemble import CHUNK_DIR, program_sources
from eggscene.shading.program import ProgramKey
from tools import docs

ROOT = Path(__file__).resolve().parents[2]
INDENTED = textwrap.indent(FORMULA, "    ")


def test_the_format_reference_has_the_formula():
    assert INDENTED in markdown()
    assert INDENTED in (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8")


def test_the_cpu_references_docstring_has_the_formula():
    assert INDENTED in cpu_formula.__doc__


def test_the_text_is_the_comment_atop_the_chunk_that_computes_it():
    header = "\n".join(f"//   {line}" for line in FORMULA.splitlines())
    assert formula.CHUNK == CHUNK_DIR / "formula.glsl"
    assert f"// FORMULA\n{header}\n// FORMULA\n" in formula.CHUNK.read_text(encoding="utf-8")
    for key in (ProgramKey(), ProgramKey(function=("my_light.glsl", "vec3 light_term();"))):
        assert any(header in source.text for source in program_sources(key))


def test_no_other_chunk_holds_a_copy_of_the_formula():
    att_line = f"att = {attenuation()}"
    holders = [p.name for p in CHUNK_DIR.glob("*.glsl") if att_line in p.read_text("utf-8")]
    assert holders == ["formula.glsl"]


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
