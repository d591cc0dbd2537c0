"""docs/scene-format.md: the user's reference, generated from the field tables and committed."""

from __future__ import annotations

import re
from pathlib import Path

import jsonschema
import yaml

from eggscene import load_scene_text
from eggscene.config.markdown import EXAMPLE, markdown, tables
from eggscene.config.schema import schema

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_reference_is_what_the_tables_give():
    committed = (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8")
    assert committed == markdown(), "regenerate: eggscene schema --markdown -o docs/scene-format.md"


def test_every_key_has_a_row_with_its_default_and_range():
    text = markdown()
    for _, table, _ in tables():
        section = text.split(f'<a id="{table.name}"></a>', 1)[1].split("<a id=", 1)[0]
        for f in table.fields:
            row = next(line for line in section.splitlines() if line.startswith(f"| `{f.key}` |"))
            assert f.doc.replace("|", "\\|") in row, (table.name, f.key)
    assert "| `fov_y` | number | >= 0.112 and < 180, degrees | `70` |" in text
    assert "| `resolution` | integer | >= 4 and <= 2048 | `64` |" in text  # the egg's
    assert "| `resolution` | integer | >= 2 and <= 256 | `8` |" in text  # the teapot's


def test_it_says_angles_are_degrees_and_gives_the_azimuth_convention_and_formula():
    text = markdown()
    assert "**Angles are degrees**" in text
    assert "x = cx + R cos(azimuth) cos(elevation)" in text
    assert "att = 1 / (constant + linear*d + quadratic*d^2)" in text


def test_its_links_lead_to_sections_it_has():
    text = markdown()
    anchors = set(re.findall(r'<a id="([^"]+)"></a>', text))
    assert set(re.findall(r"\]\(#([^)]+)\)", text)) <= anchors


def test_its_example_is_a_scene_that_loads_cleanly_and_validates():
    scene = load_scene_text(EXAMPLE, name="example.yaml")
    assert scene.warnings == () and [light.name for light in scene.lights] == ["blue", "yellow"]
    validator = jsonschema.Draft202012Validator(schema())
    assert list(validator.iter_errors(yaml.safe_load(EXAMPLE))) == []
    assert EXAMPLE in markdown()
