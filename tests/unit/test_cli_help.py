"""`--help` points at the scene format's reference, docs/scene-format.md."""

from __future__ import annotations

from pathlib import Path

import pytest

from eggscene.cli import COMMANDS, main


@pytest.mark.parametrize("command", [[], ["check"], ["render"], ["run"], ["shader"]], ids=str)
def test_help_names_the_format_reference(capsys, monkeypatch, command):
    monkeypatch.setenv("COLUMNS", "60")  # narrow: the path must not be wrapped at its hyphen
    with pytest.raises(SystemExit) as exit_:
        main([*command, "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert "docs/scene-format.md" in out
    assert "SCENE_FORMAT" not in out


def test_commands_stay_a_table_of_module_and_help():
    assert all(
        isinstance(module, str)
        and module.startswith("eggscene.commands.")
        and isinstance(text, str)
        for module, text in COMMANDS.values()
    )


def test_shader_help_offers_the_stages_there_are(capsys):
    with pytest.raises(SystemExit):
        main(["shader", "--help"])
    out = capsys.readouterr().out
    assert "{vertex,geometry,fragment,all}" in out and "both" not in out and "old name" not in out


def test_the_reference_names_what_the_keys_hold():
    text = (Path(__file__).resolve().parents[2] / "docs" / "scene-format.md").read_text()
    assert "| `u` | [from, to] numbers |" in text and "| `v` | [from, to] numbers |" in text
    assert "| `size` | [w, h] integers |" in text
    assert "the lights (point, directional, spot), at most 8" in text
    assert "(on `check`, `render`, `run`, `shader`, `export`, `explain` and" in text
