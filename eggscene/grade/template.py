"""The starter file a student fills in (`eggscene grade --template`): the signature of
`light_term`, the members of `Light` and `Material` and the formula, documented."""

from __future__ import annotations

from pathlib import Path

TEMPLATE = Path(__file__).with_name("template.glsl")


def template() -> str:
    """The starter file's text (shipped with the package, so read whole)."""
    return TEMPLATE.read_text(encoding="utf-8")
