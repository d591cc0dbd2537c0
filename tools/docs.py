"""Regenerate every committed text that is generated from the code, or check that it is current.

    python -m tools.docs           # write docs/scene-format.md, docs/eggscene.schema.json and
                                   # the README's formula block
    python -m tools.docs --check   # exit 1, naming each stale file, when one differs

The format's reference and schema come from the field tables (`eggscene schema`); the README's
block between the FORMULA markers is the formula's text, `eggscene.scene.formula.FORMULA`, as
an indented Markdown code block. A change to the formula or to a table is then one edit and
this command, and tests/unit/test_formula.py and test_config_markdown.py fail until it has run.
"""

from __future__ import annotations

import argparse
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path

from eggscene.config.markdown import markdown
from eggscene.config.schema import schema_text
from eggscene.files import write_atomically
from eggscene.scene.formula import FORMULA

ROOT = Path(__file__).resolve().parents[1]
BEGIN = "<!-- FORMULA: generated from eggscene/scene/formula.py by python -m tools.docs -->"
END = "<!-- /FORMULA -->"


def readme_formula_block() -> str:
    """The README's block, markers included: the formula as an indented code block."""
    return f"{BEGIN}\n\n{textwrap.indent(FORMULA, '    ')}\n{END}"


def readme(text: str) -> str:
    """`text` (the README) with its formula block replaced by the current one."""
    start, end = text.find(BEGIN), text.find(END)
    if start < 0 or end < start:
        raise ValueError(f"README.md has no block between {BEGIN!r} and {END!r}")
    return text[:start] + readme_formula_block() + text[end + len(END):]


def targets() -> dict[Path, Callable[[str], str]]:
    """Each generated file and how its new text follows from its current one."""
    return {
        ROOT / "docs" / "scene-format.md": lambda _: markdown(),
        ROOT / "docs" / "eggscene.schema.json": lambda _: schema_text(),
        ROOT / "README.md": readme,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.docs", description="regenerate the docs")
    parser.add_argument("--check", action="store_true", help="only say which files are stale")
    args = parser.parse_args(argv)
    stale = []
    for path, make in targets().items():
        old = path.read_text(encoding="utf-8")
        new = make(old)
        if new == old:
            continue
        stale.append(path)
        if not args.check:
            write_atomically(path, lambda f, text=new: f.write(text.encode("utf-8")))
            print(f"wrote {path.relative_to(ROOT)}")
    if args.check and stale:
        for path in stale:
            print(f"{path.relative_to(ROOT)} is stale: run python -m tools.docs", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
