"""`eggscene schema`: prints the JSON Schema or (--markdown) the reference; --check FILE."""

from __future__ import annotations

import json
from pathlib import Path

from eggscene import cli
from eggscene.config.markdown import markdown

ROOT = Path(__file__).resolve().parents[2]


def test_it_prints_the_schema_as_json(capsys):
    assert cli.main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out)["title"] == "eggscene scene"


def test_markdown_writes_the_reference(tmp_path: Path, capsys):
    out = tmp_path / "format.md"
    assert cli.main(["schema", "--markdown", "-o", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == markdown()


def test_check_says_whether_a_file_is_up_to_date(tmp_path: Path, capsys):
    assert cli.main(["schema", "--check", str(ROOT / "docs" / "eggscene.schema.json")]) == 0
    stale = tmp_path / "old.md"
    stale.write_text("# old\n", encoding="utf-8")
    assert cli.main(["schema", "--markdown", "--check", str(stale)]) == 1
    err = capsys.readouterr().err
    assert f"{stale}: out of date; regenerate with eggscene schema --markdown -o {stale}" in err
    assert cli.main(["schema", "--check", str(tmp_path / "missing.json")]) == 1
