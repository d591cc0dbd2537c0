"""The files eggscene ships: its example scenes and the scene format's reference and schema.

An installed eggscene carries them as the packages `eggscene.examples` and
`eggscene.reference` (pyproject.toml maps the repository's scenes/ and docs/ there); in a
checkout, or an editable install of one, they are those folders themselves.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

CHECKOUT = Path(__file__).resolve().parent.parent  # the repository, when run from one
FORMAT_REFERENCE = "scene-format.md"
SCHEMA = "eggscene.schema.json"


def _folder(package: str, checkout: str) -> Path:
    # A folder of data, no __init__.py: a namespace package, found by its spec's locations.
    spec = importlib.util.find_spec(f"eggscene.{package}")
    if spec is None or not spec.submodule_search_locations:  # a checkout's own folder
        return CHECKOUT / checkout
    return Path(next(iter(spec.submodule_search_locations)))


def examples_folder() -> Path:
    """Where the example scenes are."""
    return _folder("examples", "scenes")


def example_scenes() -> list[Path]:
    """The example scene files, by name."""
    return sorted(examples_folder().glob("*.yaml"))


def format_reference() -> Path:
    """The scene format's reference (Markdown): every key, its type, range and default."""
    return _folder("reference", "docs") / FORMAT_REFERENCE


def schema() -> Path:
    """The scene format's JSON Schema, for an editor's `$schema`."""
    return _folder("reference", "docs") / SCHEMA
