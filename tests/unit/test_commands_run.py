"""`eggscene run`'s failures are one line and an exit status, never a traceback."""

from __future__ import annotations

import argparse
import sys
import types
from pathlib import Path

import pytest

from eggscene.commands import run as run_command

SCENE = str(Path(__file__).parents[2] / "scenes" / "two_lights.yaml")


def fake_app(monkeypatch: pytest.MonkeyPatch, error: Exception) -> None:
    def failing_run(*_: object, **__: object) -> int:
        raise error

    monkeypatch.setitem(sys.modules, "eggscene.app.window", types.SimpleNamespace(run=failing_run))
    import eggscene.app

    monkeypatch.setattr(eggscene.app, "window", sys.modules["eggscene.app.window"], raising=False)
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.delenv("EGGSCENE_TRACEBACK", raising=False)


def args() -> argparse.Namespace:
    return argparse.Namespace(scene=SCENE, overrides=[])


def test_a_window_system_failure_is_one_line_and_status_1(monkeypatch, capsys):
    fake_app(monkeypatch, RuntimeError("GLX: no visual with a depth buffer\nmore detail"))
    assert run_command.run(args()) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "eggscene run: cannot open the window: RuntimeError: GLX: no visual with a depth "
        "buffer (EGGSCENE_TRACEBACK=1 shows the traceback)"
    ]


def test_the_traceback_is_there_when_asked_for(monkeypatch):
    fake_app(monkeypatch, RuntimeError("boom"))
    monkeypatch.setenv("EGGSCENE_TRACEBACK", "1")
    with pytest.raises(RuntimeError, match="boom"):
        run_command.run(args())


def test_a_bad_scene_is_reported_before_any_window(monkeypatch, capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("lights: [{colr: [1, 1, 1]}]\n")
    fake_app(monkeypatch, AssertionError("the window must not be opened"))
    assert run_command.run(argparse.Namespace(scene=str(bad), overrides=[])) == 1
    assert "lights[0].colr: unknown key (did you mean 'color'?)" in capsys.readouterr().err
