"""What the table-driven walker says beyond one value's range: scenes that show nothing,
hints that fit the key, YAML 1.1's booleans, and the warnings `check --strict` refuses."""

from __future__ import annotations

import pytest

from eggscene import SceneError, load_scene_text


def problems(text: str) -> list[str]:
    with pytest.raises(SceneError) as info:
        load_scene_text(text, name="s.yaml")
    return [str(p) for p in info.value.problems]


def warnings(text: str, *overrides: str) -> list[str]:
    return [str(w) for w in load_scene_text(text, name="s.yaml", overrides=overrides).warnings]


def test_a_file_with_only_a_title_is_refused_like_an_empty_one():
    (found,) = problems("title: Nothing here\n")
    assert found.startswith("s.yaml:1:1: no 'objects' and no 'lights' (a scene needs at least")
    assert problems("window: {size: [100, 100]}\n")[0].startswith("s.yaml:1:1: no 'objects'")


def test_objects_without_lights_or_lights_without_objects_load_with_a_warning():
    assert warnings("objects: [{shape: egg}]\n") == [
        "s.yaml:1:1: no 'lights': only emission and the global ambient light the objects "
        "(add lights: [...], or write 'lights: []' to say so)"
    ]
    assert warnings("lights: [{name: a}]\n")[0].startswith("s.yaml:1:1: no 'objects'")
    assert warnings("objects: [{shape: egg}]\nlights: []\n") == []


def test_a_list_hint_takes_the_numbers_written_or_the_keys_own_default():
    (found,) = problems("lights: []\nwindow: {size: 800x600}\n")
    assert found.endswith("got '800x600' (e.g. [800, 600])")
    (found,) = problems("lights: []\nwindow: {size: big}\n")
    assert found.endswith("(e.g. [800, 800])")  # window.size's default, not [0.5, 0.5]
    (found,) = problems("lights: [{position: 1 0 0}]\n")
    assert found.endswith("(e.g. [1, 0, 0])")


@pytest.mark.parametrize("word", ["on", "off", "yes", "No"])
def test_a_yaml_1_1_boolean_where_a_word_belongs_says_to_quote_it(word: str):
    (found,) = problems(f"lights: [{{name: {word}}}]\n")
    assert f"got {word} (which YAML reads as the boolean" in found
    assert found.endswith(f'(quote it to keep it a word: "{word}")')
    load_scene_text(f'lights: [{{name: "{word}"}}]\n')  # quoted, it is a name


def test_a_true_where_a_word_belongs_is_a_plain_type_error():
    (found,) = problems("lights: [{name: true}]\n")
    assert "got true (a boolean)" in found and "quote" not in found


def test_a_colour_of_whole_numbers_above_1_looks_like_0_255():
    assert warnings("lights: [{color: [255, 128, 0]}]\nobjects: []\n") == [
        "s.yaml:1:18: lights[0].color: [255, 128, 0] looks like 0-255; colours are 0..1 "
        "(e.g. [1, 0.502, 0])"
    ]
    assert warnings("lights: [{color: [2.0, 1, 1]}]\nobjects: []\n") == []  # a float: meant
    assert warnings("lights: [{color: [1, 1, 0]}]\nobjects: []\n") == []


def test_a_background_of_0_255_is_an_error_that_says_so():
    (found,) = problems("lights: []\nwindow: {background: [255, 0, 0]}\n")
    assert found.endswith("(colours are 0..1, not 0-255: e.g. [1, 0, 0])")


@pytest.mark.parametrize(
    ("value", "degrees"), [(1.5708, 90), (3.1416, 180), (0.7854, 45), (6.2832, 360), (-1.5708, -90)]
)
def test_an_angle_that_equals_a_radian_value_warns_that_angles_are_degrees(value, degrees):
    found = warnings(f"lights: [{{orbit: {{azimuth: {value}}}}}]\nobjects: []\n")
    assert found == [
        f"s.yaml:1:28: lights[0].orbit.azimuth: {value:g} looks like radians; angles are "
        f"degrees (did you mean {degrees}?)"
    ]


def test_ordinary_angles_and_other_fields_give_no_warning():
    assert warnings("lights: [{orbit: {azimuth: 90, radius: 1.5708}}]\nobjects: []\n") == []


def test_warnings_come_in_reading_order_and_from_set_too():
    found = warnings(
        "objects: [{shape: egg, rotation: {angle: 3.1416}}]\nlights: [{color: [0, 0, 255]}]\n",
        "lights.0.orbit.azimuth=1.5708",
    )
    assert [w.split(": ")[0] for w in found] == [
        "s.yaml:1:42", "s.yaml:2:18", "--set #1"
    ]
    assert found[2].endswith("lights[0].orbit.azimuth: 1.5708 looks like radians; angles are "
                             "degrees (did you mean 90?)")


@pytest.mark.parametrize(
    ("color", "warned"),
    [("[0, 0, 2]", False), ("[2, 1, 1]", False), ("[1.5, 3, 4]", False), ("[0, 0, 3]", True),
     ("[0, 2, 2]", True), ("[255, 255, 0]", True), ("[0, 0, 200]", True)],
)  # fmt: skip
def test_only_a_colour_that_really_looks_like_0_255_is_warned(color, warned):
    """Colours above 1 are allowed (an over-bright light): [0, 0, 2] is one. Whole numbers
    with one above 2, or most above 1, are 8-bit levels."""
    found = warnings("objects: [{shape: egg}]\nlights: [{color: [1, 1, 1]}]\n",
                     f"lights.0.color={color}")  # fmt: skip
    assert (any("looks like 0-255" in w for w in found)) is warned, found


def test_a_set_value_is_placed_at_its_option_by_number():
    found = warnings("objects: [{shape: egg}]\nlights: [{name: blue}]\n", "title=x",
                     "lights.blue.color=[0, 0, 200]")  # fmt: skip
    assert found == ["--set #2: lights[0].color: [0, 0, 200] looks like 0-255; colours are "
                     "0..1 (e.g. [0, 0, 0.784])"]  # fmt: skip
