"""`eggscene.commands.compare`: the sides' key differences and the side-by-side picture
(no GL)."""

from __future__ import annotations

import json

import numpy as np

from eggscene import cli
from eggscene.commands.compare import differing, side_by_side

SCENE = "scenes/two_lights.yaml"


def test_differing_names_each_path_that_differs_once():
    left = {"a": 1, "lights": [{"n": [0.0, 1.0], "x": 2}, {"n": [1.0, 0.0], "x": 3}], "R": [1]}
    right = {"a": 1, "lights": [{"n": [0.0, 1.0], "x": 5}, {"n": [0.0, 1.0], "x": 3}], "H": [1]}
    assert differing(left, right) == ["lights[0].x", "lights[1].n", "R", "H"]
    assert differing(left, left) == []


def test_side_by_side_is_the_left_then_the_right():
    left = np.zeros((2, 3, 3), np.uint8)
    right = np.full((2, 3, 3), 7, np.uint8)
    both = side_by_side(left, right)
    assert both.shape == (2, 6, 3)
    assert np.array_equal(both[:, :3], left) and np.array_equal(both[:, 3:], right)


def test_explain_compare_json_gives_both_sides_and_what_differs(capsys):
    status = cli.main(["explain", SCENE, "--pixel", "400,400", "--no-gpu", "--json",
                       "--compare", "lighting.model=blinn"])  # fmt: skip
    assert status == 0
    [doc] = json.loads(capsys.readouterr().out)
    assert doc["compare"] == ["lighting.model=blinn"]
    assert (doc["left"]["model"], doc["right"]["model"]) == ("phong", "blinn")
    assert "model" in doc["differ"] and "lights[0].R" in doc["differ"]
    assert "lights[0].ambient" not in doc["differ"]  # the same light, the same ambient term
    assert doc["left"]["lights"][0]["ambient"] == doc["right"]["lights"][0]["ambient"]


def test_explain_compare_text_has_both_columns_and_the_differences(capsys):
    assert cli.main(["explain", SCENE, "--pixel", "400,400", "--no-gpu",
                     "--compare", "output.encoding=srgb"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "left, the scene:" in text and "right, with output.encoding=srgb:" in text
    assert text.rstrip().endswith("differ: encoding, encoded, rgb8")


def test_explain_compare_with_the_same_values_differs_in_nothing(capsys):
    assert cli.main(["explain", SCENE, "--pixel", "400,400", "--no-gpu",
                     "--compare", "lighting.model=phong"]) == 0  # fmt: skip
    assert capsys.readouterr().out.rstrip().endswith("differ: nothing")


def test_a_bad_compare_is_the_loader_s_located_error(capsys):
    assert cli.main(["explain", SCENE, "--pixel", "1,1", "--no-gpu",
                     "--compare", "lighting.modle=blinn"]) == 1  # fmt: skip
    assert "lighting.modle: unknown key" in capsys.readouterr().err
