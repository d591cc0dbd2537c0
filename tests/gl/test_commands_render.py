"""`eggscene render`'s arguments: a time that is not a finite number is a usage error (exit
status 2, one line from argparse), before any scene is loaded or anything drawn."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from eggscene import cli
from eggscene.commands.common import finite_float

SCENE = str(Path(__file__).parents[2] / "scenes" / "two_lights.yaml")


@pytest.mark.parametrize(
    "time",
    [["--time", "nan"], ["--time", "inf"], ["--time", "1e400"], ["--time=-inf"],
     ["--time=-1e400"], ["--time", "NaN"], ["--time", "soon"]],
    ids=" ".join,
)  # fmt: skip
def test_a_time_that_is_not_finite_is_a_usage_error(tmp_path, capsys, time):
    out = tmp_path / "x.png"
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, "-o", str(out), *time])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    value = time[-1].split("=")[-1]
    assert f"error: argument --time: expected a finite number, not {value!r}" in err
    assert "Traceback" not in err and not out.exists()


def test_minus_inf_as_its_own_word_is_a_usage_error_too(tmp_path, capsys):
    # argparse takes "-inf" for an option (it is no negative number to it): still status 2.
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, "-o", str(tmp_path / "x.png"), "--time", "-inf"])
    assert exit_.value.code == 2
    assert "argument --time" in capsys.readouterr().err


@pytest.mark.parametrize(("text", "value"), [("0.5", 0.5), ("-2", -2.0), ("1e3", 1000.0)])
def test_finite_float_takes_finite_numbers(text, value):
    assert finite_float(text) == value


@pytest.mark.parametrize("text", ["nan", "-nan", "inf", "-Infinity", "1e400", "", "1,5"])
def test_finite_float_refuses_the_rest(text):
    with pytest.raises(argparse.ArgumentTypeError, match="expected a finite number, not "):
        finite_float(text)
