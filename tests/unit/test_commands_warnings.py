"""Warnings (a scene that is valid but probably not what was meant) are printed by `check`,
`render` and `run` on stderr as `FILE:LINE:COL: KEY.PATH: warning: message (hint)`, with exit
status 0; `check --strict` makes them errors. The scenes here carry hand-made warnings."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import types
from pathlib import Path

import pytest

import eggscene.app
from eggscene.cli import main
from eggscene.commands import check, common
from eggscene.commands import run as run_command
from eggscene.config.loader import load_scene
from eggscene.errors import Problem

ROOT = Path(__file__).parents[2]
SCENE = str(ROOT / "scenes" / "two_lights.yaml")
TEAPOT = str(ROOT / "scenes" / "teapot.yaml")

COLOUR = Problem(SCENE, 12, 14, "lights[0].diffuse", "[255, 255, 0] looks like 0-255",
                 "colours are 0..1")  # fmt: skip
ANGLE = Problem(SCENE, 20, 18, "lights[1].orbit.azimuth", "1.5708 looks like radians",
                "angles are degrees")  # fmt: skip
COLOUR_LINE = f"{SCENE}:12:14: lights[0].diffuse: warning: [255, 255, 0] looks like 0-255 " \
              "(colours are 0..1)"  # fmt: skip
ANGLE_LINE = f"{SCENE}:20:18: lights[1].orbit.azimuth: warning: 1.5708 looks like radians " \
             "(angles are degrees)"  # fmt: skip


@pytest.fixture
def warned(monkeypatch: pytest.MonkeyPatch) -> None:
    """two_lights.yaml loads with two warnings; every other file with none."""

    def loader(path, overrides=()):
        scene = load_scene(path, overrides=overrides)
        if str(path) == SCENE:
            scene = dataclasses.replace(scene, warnings=(COLOUR, ANGLE))
        return scene

    monkeypatch.setattr(check, "load_scene", loader)
    monkeypatch.setattr(common, "load_scene", loader)


def test_the_line_is_an_errors_form_with_warning_before_the_message():
    assert common.warning_line(COLOUR) == COLOUR_LINE
    assert str(COLOUR) in common.warning_line(COLOUR).replace("warning: ", "")
    unplaced = Problem("s.yaml", None, None, "", "no lights")
    assert common.warning_line(unplaced) == "s.yaml: warning: no lights"
    no_column = Problem("s.yaml", 3, None, "title", "empty", None)
    assert common.warning_line(no_column) == "s.yaml:3:1: title: warning: empty"


def test_check_prints_warnings_and_exits_0(warned, capsys):
    assert main(["check", SCENE, TEAPOT]) == 0
    out, err = capsys.readouterr()
    assert err.splitlines() == [COLOUR_LINE, ANGLE_LINE]
    assert out.splitlines() == [f"{SCENE}: ok, 2 warnings", f"{TEAPOT}: ok"]


def test_check_strict_makes_warnings_errors(warned, capsys):
    assert main(["check", "--strict", SCENE, TEAPOT]) == 1
    out, err = capsys.readouterr()
    assert err.splitlines() == [COLOUR_LINE, ANGLE_LINE]
    assert out.splitlines() == [f"{TEAPOT}: ok"]  # the warned file is not ok


def test_check_strict_without_warnings_is_0(warned, capsys):
    assert main(["check", "--strict", TEAPOT]) == 0
    assert capsys.readouterr() == (f"{TEAPOT}: ok\n", "")


def test_load_or_report_prints_the_warnings_and_gives_the_scene(warned, capsys):
    scene = common.load_or_report(SCENE, [])
    assert scene is not None and scene.warnings == (COLOUR, ANGLE)
    assert capsys.readouterr().err.splitlines() == [COLOUR_LINE, ANGLE_LINE]


def test_shader_prints_warnings_on_stderr_only(warned, capsys):
    assert main(["shader", SCENE]) == 0
    out, err = capsys.readouterr()
    assert err.splitlines() == [COLOUR_LINE, ANGLE_LINE]
    assert "warning" not in out


def test_run_prints_warnings_then_opens_the_window(warned, capsys, monkeypatch):
    opened = []

    def fake_run(path, scene, overrides, watcher, **sides):  # compare, right: one side here
        opened.append(scene)
        return 0

    monkeypatch.setitem(sys.modules, "eggscene.app.window", types.SimpleNamespace(run=fake_run))
    monkeypatch.setattr(eggscene.app, "window", sys.modules["eggscene.app.window"], raising=False)
    monkeypatch.setenv("DISPLAY", ":99")
    assert run_command.run(argparse.Namespace(scene=SCENE, overrides=[])) == 0
    assert len(opened) == 1 and opened[0].warnings == (COLOUR, ANGLE)
    assert capsys.readouterr().err.splitlines() == [COLOUR_LINE, ANGLE_LINE]
