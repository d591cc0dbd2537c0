"""`eggscene scenes [DIR]` and `eggscene docs` in a checkout: the repository's own folders."""

from __future__ import annotations

from pathlib import Path

from eggscene import cli, resources

ROOT = Path(__file__).resolve().parents[2]


def test_scenes_lists_the_examples_one_a_line(capsys):
    assert cli.main(["scenes"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [str(p) for p in sorted((ROOT / "scenes").glob("*.yaml"))]


def test_scenes_dir_copies_them_with_the_schema_and_keeps_what_is_there(tmp_path, capsys):
    lab = tmp_path / "lab" / "week5"
    (lab).mkdir(parents=True)
    (lab / "teapot.yaml").write_text("# the student's own\n")
    assert cli.main(["scenes", str(lab)]) == 0
    out = capsys.readouterr().out
    assert f"{lab / 'teapot.yaml'}: already there, kept" in out
    assert (lab / "teapot.yaml").read_text() == "# the student's own\n"
    copied = (lab / "two_lights.yaml").read_text()
    original = (ROOT / "scenes" / "two_lights.yaml").read_text()
    assert copied == original.replace("$schema=../docs/", "$schema=", 1) != original
    assert (lab / resources.SCHEMA).read_bytes() == (ROOT / "docs" / resources.SCHEMA).read_bytes()
    assert cli.main(["check", *map(str, sorted(lab.glob("*.yaml")))]) == 1  # the student's
    assert "teapot.yaml" in capsys.readouterr().err


def test_scenes_into_a_file_says_so_in_one_line(tmp_path, capsys):
    (tmp_path / "x").write_text("")
    assert cli.main(["scenes", str(tmp_path / "x")]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("eggscene scenes: cannot make")


def test_docs_prints_the_reference_and_the_schema(capsys):
    assert cli.main(["docs"]) == 0
    assert capsys.readouterr().out == f"{ROOT / 'docs' / 'scene-format.md'}\n"
    assert cli.main(["docs", "--schema"]) == 0
    assert capsys.readouterr().out == f"{ROOT / 'docs' / 'eggscene.schema.json'}\n"
