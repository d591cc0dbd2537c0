"""The scene format (SCENE_FORMAT.md): defaults, every rule, and each error with its place."""

from __future__ import annotations

import math
import re
import textwrap
from pathlib import Path

import pytest
import yaml

from eggscene import SceneError, load_scene, load_scene_text
from eggscene.config import yamltree
from eggscene.config.readers import given_names
from eggscene.scene import Attenuation, Material

MINIMAL = """\
objects:
  - {name: egg, shape: egg}
lights:
  - {name: key, position: [0, 0, 10]}
"""


def load(text: str, *overrides: str):
    return load_scene_text(snippet(text), name="s.yaml", overrides=overrides)


def snippet(text: str) -> str:
    """`text` dedented; a snippet that is only about another section gets `lights: []` at
    its end (its own places unchanged), since a file with neither objects nor lights is an
    error of its own (test_a_file_with_neither_objects_nor_lights_is_refused)."""
    text = textwrap.dedent(text)
    tops = {line.split(":")[0] for line in text.splitlines() if re.match(r"[a-z_]+:", line)}
    if tops and not tops & {"objects", "lights"}:
        text = text.rstrip("\n") + "\nlights: []\n"
    return text


def problems(text: str, *overrides: str) -> list[str]:
    with pytest.raises(SceneError) as info:
        load(text, *overrides)
    return [str(p) for p in info.value.problems]


def only_problem(text: str, *overrides: str) -> str:
    found = problems(text, *overrides)
    assert len(found) == 1, found
    return found[0]


# --- defaults ---------------------------------------------------------------------------------


def test_minimal_scene_gets_every_default():
    scene = load(MINIMAL)
    assert scene.window.size == (800, 800)
    assert scene.window.background == (0, 0, 0)
    assert scene.camera.eye == (0, 0, 20) and scene.camera.up == (0, 1, 0)
    assert scene.camera.fov_y == pytest.approx(math.radians(70))
    assert (scene.camera.near, scene.camera.far) == (1, 100)
    lighting = scene.lighting
    assert (lighting.model, lighting.shading, lighting.viewer) == ("phong", "phong", "local")
    assert lighting.global_ambient == (0, 0, 0) and lighting.attenuate_ambient is False
    egg = scene.objects[0]
    assert egg.shape.resolution == 64 and egg.shape.normals == "analytic"
    assert egg.material == Material()  # OpenGL's default material
    assert egg.material.diffuse == (0.8, 0.8, 0.8) and egg.material.ambient == (0.2, 0.2, 0.2)
    light = scene.lights[0]
    assert light.diffuse == light.specular == (1, 1, 1)
    assert light.ambient == (0, 0, 0)
    assert light.attenuation == Attenuation(1, 0, 0) and light.enabled


def test_title_defaults_to_the_file_name(tmp_path: Path):
    path = tmp_path / "my_scene.yaml"
    path.write_text(MINIMAL)
    assert load_scene(path).title == "my_scene"


def test_teapot_defaults_follow_freeglut():
    scene = load("objects: [{shape: teapot}]\n")
    shape = scene.objects[0].shape
    assert (shape.resolution, shape.size) == (8, 1.0)


def test_angles_in_files_are_degrees_and_radians_inside():
    scene = load(
        """
        lights:
          - orbit: {radius: 10, azimuth: 90, elevation: -45}
        objects:
          - {shape: egg, rotation: {axis: [1, 0, 0], angle: 180}, spin: {speed: 30}}
        """
    )
    orbit = scene.lights[0].orbit
    assert orbit.azimuth == pytest.approx(math.pi / 2)
    assert orbit.elevation == pytest.approx(-math.pi / 4)
    assert scene.objects[0].rotation.angle == pytest.approx(math.pi)
    assert scene.objects[0].spin.speed == pytest.approx(math.radians(30))


def test_orbit_light_position_follows_the_exercise_formula():
    scene = load("lights: [{orbit: {radius: 2, azimuth: 90, elevation: 0, center: [1, 1, 1]}}]")
    assert scene.lights[0].world_position() == pytest.approx([1, 1, 3])


def test_color_sets_diffuse_and_specular():
    light = load("lights: [{color: [0, 0, 1]}]").lights[0]
    assert light.diffuse == light.specular == (0, 0, 1)
    light = load("lights: [{diffuse: [1, 0, 0], specular: [0, 1, 0]}]").lights[0]
    assert (light.diffuse, light.specular) == ((1, 0, 0), (0, 1, 0))


def test_materials_resolve_by_name_or_inline():
    scene = load(
        """
        materials:
          gold: {diffuse: [1, 0.8, 0], shininess: 50}
        objects:
          - {shape: egg, material: gold}
          - {shape: egg, material: {specular: [1, 1, 1]}}
        """
    )
    first, second = scene.objects
    assert first.material.diffuse == (1, 0.8, 0) and first.material.shininess == 50
    assert first.material.name == "gold"
    assert second.material.specular == (1, 1, 1) and second.material.diffuse == (0.8, 0.8, 0.8)


def test_fixed_function_preset_and_override_beside_it():
    lighting = load("lighting: {preset: fixed-function}").lighting
    assert (lighting.model, lighting.shading, lighting.viewer) == ("blinn", "gouraud", "infinite")
    assert lighting.global_ambient == (0.2, 0.2, 0.2) and lighting.attenuate_ambient
    assert lighting.shininess(Material(shininess=500)) == 128
    lighting = load("lighting: {preset: fixed-function, shading: phong}").lighting
    assert lighting.shading == "phong" and lighting.model == "blinn"
    assert load("lights: []").lighting.shininess(Material(shininess=500)) == 500


def test_scale_number_or_three_numbers():
    a, b = load("objects: [{shape: egg, scale: 2}, {shape: egg, scale: [1, 2, 3]}]").objects
    assert a.scale == (2, 2, 2) and b.scale == (1, 2, 3)


def test_children_compose_with_their_parent():
    scene = load(
        """
        objects:
          - name: group
            position: [1, 0, 0]
            children:
              - {name: egg, shape: egg, position: [0, 2, 0]}
        """
    )
    (item,) = scene.draw_items()
    assert item.node.name == "egg"
    assert item.model_matrix[:3, 3] == pytest.approx([1, 2, 0])


def test_yaml_anchors_and_merge_keys_work():
    scene = load(
        """
        lights:
          - &base {name: a, color: [1, 0, 0], attenuation: {linear: 0.05}}
          - {<<: *base, name: b}
        """
    )
    assert [light.name for light in scene.lights] == ["a", "b"]
    assert scene.lights[1].attenuation.linear == 0.05


def test_of_merged_mappings_the_first_wins_and_explicit_keys_win_over_all():
    """The YAML merge-key spec's rule (PyYAML 6.0.4 is not consistent about it: it gives the
    last mapping's fov_y here but the first's for {a: 1}, {a: 2}); neither is a duplicate."""
    scene = load(
        """
        camera: {<<: [{fov_y: 10, near: 2}, {fov_y: 20, far: 50}], near: 3}
        """
    )
    assert scene.camera.fov_y == pytest.approx(math.radians(10))
    assert (scene.camera.near, scene.camera.far) == (3, 50)


# --- errors: each with file, line, column and key path -----------------------------------------


def test_unknown_key_says_where_and_suggests():
    message = only_problem(
        """\
        lights:
          - name: a
            atenuation: {constant: 1}
        """
    )
    assert message == "s.yaml:3:5: lights[0].atenuation: unknown key (did you mean 'attenuation'?)"


def test_unknown_top_level_key_lists_known_keys_when_nothing_is_close():
    message = only_problem("zzz: 1\n")
    assert message.startswith(
        "s.yaml:1:1: zzz: unknown key (known keys here: title, output, window")


def test_duplicate_keys_are_reported_with_the_first_place():
    message = only_problem("title: a\ntitle: b\n")
    assert message == (
        "s.yaml:2:1: title: duplicate key (first given at line 1; YAML would keep only the last)"
    )


def test_duplicate_material_names_are_reported():
    message = only_problem("materials:\n  m: {}\n  m: {}\n")
    assert message.startswith("s.yaml:3:3: materials.m: duplicate key")


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("window: {size: [8, 800]}", "s.yaml:1:17: window.size[0]: 8 is out of range"),
        (
            "window: {size: [9000, 800]}",
            "s.yaml:1:17: window.size[0]: 9000 is out of range (must be >= 16 and <= 8192)",
        ),
        ("window: {size: [800]}", "s.yaml:1:16: window.size: expected a list of 2 numbers"),
        ("window: {background: [2, 0, 0]}", "s.yaml:1:23: window.background[0]: 2 is out of"),
        ("camera: {fov_y: 180}", "s.yaml:1:17: camera.fov_y: 180 is out of range (must be >="),
        ("camera: {near: 0}", "s.yaml:1:16: camera.near: 0 is out of range (must be > 0)"),
        ("camera: {near: 5, far: 2}", "s.yaml:1:24: camera.far: far (2) must be greater than"),
        ("camera: {up: [0, 0, 1]}", "s.yaml:1:14: camera.up: up is parallel to the view"),
        ("camera: {up: [0, 0, 0]}", "s.yaml:1:14: camera.up: up is the zero vector"),
        ("camera: {eye: [0, 0, 0]}", "s.yaml:1:15: camera.eye: eye and target are the same"),
        ("camera: {eye: [0, 0, .nan]}", "s.yaml:1:22: camera.eye[2]: expected a finite number"),
        ("camera: {eye: [0, 0, .inf]}", "s.yaml:1:22: camera.eye[2]: expected a finite number"),
        ("camera: {eye: [0, 0, '1']}", "s.yaml:1:22: camera.eye[2]: expected a number, got '1'"),
        (
            "camera: {eye: [0, 0, yes]}",
            "s.yaml:1:22: camera.eye[2]: expected a number, got yes (which YAML reads as the "
            "boolean true)",
        ),
        (
            "lighting: {model: phongg}",
            "s.yaml:1:19: lighting.model: 'phongg' is not allowed (did you mean 'phong'?)",
        ),
        (
            "lighting: {shading: smooth}",
            "s.yaml:1:21: lighting.shading: 'smooth' is not allowed (one of: phong, gouraud, flat)",
        ),
        (
            "lighting: {attenuate_ambient: 1}",
            "s.yaml:1:31: lighting.attenuate_ambient: expected true or false",
        ),
        ("lighting: {preset: opengl}", "s.yaml:1:20: lighting.preset: 'opengl' is not allowed"),
        ("materials: {m: {shininess: -1}}", "s.yaml:1:28: materials.m.shininess: -1 is out of"),
        ("materials: {m: {diffuse: [1, -1, 0]}}", "s.yaml:1:30: materials.m.diffuse[1]: -1 is"),
        ("materials: {m: [1, 2]}", "s.yaml:1:16: materials.m: expected a mapping"),
        ("objects: [{shape: cube}]", "s.yaml:1:19: objects[0].shape: 'cube' is not allowed"),
        (
            "objects: [{shape: egg, resolution: 63}]",
            "s.yaml:1:36: objects[0].resolution: 63 is odd",
        ),
        (
            "objects: [{shape: egg, resolution: 4096}]",
            "s.yaml:1:36: objects[0].resolution: 4096 is out of range (must be >= 4 and <= 2048)",
        ),
        (
            "objects: [{shape: egg, resolution: 2.5}]",
            "s.yaml:1:36: objects[0].resolution: expected an integer",
        ),
        ("objects: [{shape: teapot, resolution: 1}]", "s.yaml:1:39: objects[0].resolution: 1 is"),
        (
            "objects: [{shape: teapot, resolution: 300}]",
            "s.yaml:1:39: objects[0].resolution: 300 is out of range (must be >= 2 and <= 256)",
        ),
        ("objects: [{shape: egg, size: 2}]", "s.yaml:1:30: objects[0].size: egg takes no size"),
        ("objects: [{shape: egg, normals: smooth}]", "s.yaml:1:33: objects[0].normals: 'smooth'"),
        (
            "objects: [{shape: egg, material: gld}]",
            "s.yaml:1:34: objects[0].material: unknown material 'gld' (no materials are defined)",
        ),
        ("objects: [{shape: egg, scale: 0}]", "s.yaml:1:31: objects[0].scale: a scale must not"),
        ("objects: [{shape: egg, scale: [1, 0, 1]}]", "s.yaml:1:31: objects[0].scale: a scale"),
        (
            "objects: [{shape: egg, rotation: {axis: [0, 0, 0]}}]",
            "s.yaml:1:41: objects[0].rotation.axis: axis must not be zero",
        ),
        ("objects: [{resolution: 8}]", "s.yaml:1:24: objects[0].resolution: only a node with a"),
        ("objects: {a: 1}", "s.yaml:1:10: objects: expected a list, got a mapping"),
        (
            "lights: [{attenuation: {constant: 0}}]",
            "s.yaml:1:24: lights[0].attenuation: constant, linear and quadratic are all 0",
        ),
        (
            "lights: [{attenuation: {linear: -1}}]",
            "s.yaml:1:33: lights[0].attenuation.linear: -1 is out of range",
        ),
        ("lights: [{orbit: {radius: 0}}]", "s.yaml:1:27: lights[0].orbit.radius: 0 is out of"),
        (
            "lights: [{position: [0, 0, 1], orbit: {radius: 1}}]",
            "s.yaml:1:39: lights[0].orbit: give either position or orbit, not both",
        ),
        (
            "lights: [{color: [1, 1, 1], diffuse: [1, 0, 0]}]",
            "s.yaml:1:38: lights[0].diffuse: give either color or diffuse, not both",
        ),
        (
            "lights: [{position: [0, 0, 1], control: {button: left}}]",
            "s.yaml:1:41: lights[0].control: only an orbit light can be controlled",
        ),
        (
            "lights: [{orbit: {radius: 1}, control: {button: top}}]",
            "s.yaml:1:49: lights[0].control.button: 'top' is not allowed",
        ),
        ("lights: [{enabled: maybe}]", "s.yaml:1:20: lights[0].enabled: expected true or false"),
        ("camera: {<<: 5}", "s.yaml:1:14: camera.<<: `<<` must merge a mapping or a list of"),
        (
            "camera: {<<: [5, {fov_y: 10}]}",
            "s.yaml:1:15: camera.<<: `<<` must merge a mapping or a list of mappings",
        ),
        ("materials: {<<: [m]}", "s.yaml:1:18: materials.<<: `<<` must merge a mapping or a"),
        ("title: [a]", "s.yaml:1:8: title: expected a non-empty string"),
    ],
)
def test_each_bad_value_is_located_and_explained(text: str, expected: str):
    assert only_problem(text + "\n").startswith(expected)


def test_more_than_eight_lights():
    text = "lights:\n" + "".join(f"  - {{name: l{i}}}\n" for i in range(9))
    assert only_problem(text).startswith("s.yaml:2:3: lights: 9 lights, at most 8")


def test_duplicate_names():
    found = problems("lights: [{name: a}, {name: a}]\nobjects: [{name: e, shape: egg}, {name: e}]")
    assert any(
        "lights[1].name: light name 'a' is used twice (also at lights[0].name)" in p for p in found
    )
    assert any("objects[1].name: object name 'e' is used twice" in p for p in found)


def test_two_controls_on_one_button():
    message = only_problem(
        """\
        camera: {control: {button: left}}
        lights:
          - {orbit: {radius: 5}, control: {button: left}}
        """
    )
    assert message == (
        "s.yaml:3:44: lights[0].control.button: the left button is already bound "
        "(by camera.control.button; one control per button)"
    )


def test_three_mistakes_give_three_located_messages():
    found = problems(
        """\
        camera: {fov_y: 0}
        lights:
          - {name: a, colour: [1, 1, 1]}
        objects:
          - {shape: egg, resolution: 7}
        """
    )
    assert [p.split(": ")[0] for p in found] == ["s.yaml:1:17", "s.yaml:3:15", "s.yaml:5:30"]


def test_yaml_syntax_error_names_line_and_column():
    message = only_problem("lights:\n  - {name: a\n")
    assert message.startswith("s.yaml:2:5: YAML syntax error")  # the `{` never closed


def test_empty_file_and_not_a_mapping():
    assert only_problem("").startswith("s.yaml: file is empty")
    assert only_problem("# just a comment\n").startswith("s.yaml: file is empty")
    assert only_problem("[1, 2]").startswith("s.yaml:1:1: expected a mapping")
    assert only_problem("just text").startswith("s.yaml:1:1: expected a mapping")


def test_unsafe_tags_are_not_executed():
    message = only_problem("title: !!python/object/apply:os.system ['echo hacked']\n")
    assert message.startswith("s.yaml:1:8: title: expected a non-empty string")


def test_huge_file_is_refused_before_parsing(tmp_path: Path):
    path = tmp_path / "big.yaml"
    path.write_text("# " + "x" * 1_100_000 + "\n")
    with pytest.raises(SceneError, match="over the 1,000,000-byte limit"):
        load_scene(path)


def test_alias_bomb_is_refused():
    lines = ["a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for i in range(1, 9):
        prev, name = chr(96 + i), chr(97 + i)
        lines.append(f"{name}: &{name} [{', '.join(['*' + prev] * 10)}]")
    with pytest.raises(SceneError, match="expands to more than 100,000 values"):
        load("\n".join(lines))


def test_missing_and_unreadable_files(tmp_path: Path):
    with pytest.raises(SceneError, match="no such file"):
        load_scene(tmp_path / "nope.yaml")
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"title: caf\xe9\n")
    with pytest.raises(SceneError, match="not UTF-8"):
        load_scene(bad)


def test_error_is_a_distinct_exception_carrying_the_problems():
    with pytest.raises(SceneError) as info:
        load("camera: {near: -1, far: -2}")
    error = info.value
    assert not isinstance(error, ValueError)
    assert len(error.problems) == 2
    assert str(error) == "\n".join(str(p) for p in error.problems)
    assert error.problems[0].line == 1 and error.problems[0].path == "camera.near"


# --- --set overrides ---------------------------------------------------------------------------


TWO = """\
lights:
  - {name: blue, color: [0, 0, 1], orbit: {radius: 10, azimuth: 45}}
  - {name: yellow, color: [1, 1, 0], orbit: {radius: 12}}
objects: [{name: egg, shape: egg}]
"""


def test_override_by_name_and_by_index():
    scene = load(
        TWO, "lights.blue.orbit.azimuth=90", "lights[1].orbit.radius=3", "objects.0.resolution=16"
    )
    assert scene.lights[0].orbit.azimuth == pytest.approx(math.pi / 2)
    assert scene.lights[1].orbit.radius == 3
    assert scene.objects[0].shape.resolution == 16


def test_override_adds_missing_keys_and_parses_yaml_values():
    scene = load(TWO, "lighting.model=blinn", "window.background=[0.5, 0.5, 0.5]")
    assert scene.lighting.model == "blinn"
    assert scene.window.background == (0.5, 0.5, 0.5)


def test_override_values_are_validated_like_the_file():
    found = problems(TWO, "lights.blue.orbit.radius=-2", "objects.0.resolution=abc")
    assert found == [
        "--set #1: lights[0].orbit.radius: -2 is out of range (must be > 0)",
        "--set #2: objects[0].resolution: expected an integer, "
        "got 'abc' (a whole number such as 64, without quotes)",
    ]


def test_override_to_a_missing_item_names_the_items():
    assert only_problem(TWO, "lights.green.color=[0, 1, 0]") == (
        "--set #1: lights.green: no item 'green' in this list "
        "(it has 2 items, named blue, yellow)"
    )


def test_malformed_override():
    assert "KEY.PATH=VALUE" in only_problem(TWO, "lights.blue")
    assert "not valid YAML" in only_problem(TWO, "title=[a")


def test_override_errors_and_file_errors_come_together():
    found = problems("camera: {fov_y: 0}\n", "camera.near=-1")
    assert [p.split(":")[0] for p in found] == ["s.yaml", "--set #1"]


def _alias_bomb() -> str:
    """Ten lists of ten aliases of the one before: 10**10 values once expanded."""
    lists = ["&a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for i in range(1, 10):
        lists.append(f"&{chr(97 + i)} [{', '.join(['*' + chr(96 + i)] * 10)}]")
    return f"[{', '.join(lists)}]"


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("objects=&a [{shape: egg, children: *a}]", "value contains itself through an alias"),
        ("materials=&a {<<: *a}", "value contains itself through an alias"),
        (f"title={_alias_bomb()}", "value expands to more than 100,000 values through aliases"),
    ],
    ids=["cyclic list", "cyclic merge", "exponential"],
)
def test_an_override_with_a_cyclic_or_exploding_alias_is_refused(override: str, message: str):
    assert only_problem(TWO, override).startswith(f"--set #1: {message}; refused (")


# --- the result is frozen ---------------------------------------------------------------------


def test_scene_is_immutable():
    scene = load(MINIMAL)
    with pytest.raises(AttributeError):
        scene.title = "x"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        scene.lights[0].orbit = None  # type: ignore[misc]
    assert isinstance(scene.objects, tuple) and isinstance(scene.lights, tuple)


# --- found by review: each of these failed before its fix ---------------------------------------


def test_exponent_notation_is_a_number_as_in_yaml_1_2():
    """PyYAML (YAML 1.1) reads 1e-3 as the string '1e-3'; a scene reads it as 0.001."""
    light = load(
        "lights: [{attenuation: {linear: 5E-2, quadratic: 1e-3}, ambient: [1e0, 0, 2.5e-1]}]"
    )
    assert (light := light.lights[0]).attenuation == Attenuation(1, 0.05, 0.001)
    assert light.ambient == (1, 0, 0.25)
    assert only_problem("camera: {fov_y: 1e400}") == (
        "s.yaml:1:17: camera.fov_y: expected a finite number, got inf "
        "(NaN and infinity are not allowed)"
    )
    assert "expected a number, got '1e3'" in only_problem("camera: {fov_y: '1e3'}")
    assert load(TWO, "lights.blue.orbit.radius=2e1").lights[0].orbit.radius == 20


def test_near_beyond_the_default_far_is_an_error():
    assert only_problem("camera: {near: 200}") == (
        "s.yaml:1:16: camera.near: far (100) must be greater than near (200) "
        "(far is 100 unless given; give a larger far)"
    )


def test_unnamed_items_do_not_clash_with_named_ones():
    scene = load(
        """
        objects:
          - {name: egg1, shape: egg}
          - {shape: egg}
          - {shape: teapot}
          - {name: teapot2, shape: teapot}
        lights:
          - {}
          - {name: light0}
          - {name: light1}
          - {}
        """
    )
    assert [o.name for o in scene.objects] == ["egg1", "egg2", "teapot3", "teapot2"]
    assert [light.name for light in scene.lights] == ["light2", "light0", "light1", "light3"]


def test_unnamed_object_avoids_a_name_given_deeper_in_the_tree():
    scene = load(
        "objects:\n  - {shape: egg}\n  - {name: g, children: [{name: egg0, shape: egg}]}\n"
    )
    names = [scene.objects[0].name, scene.objects[1].children[0].name]
    assert names[1] == "egg0" and names[0] != "egg0"


def test_one_bad_item_of_a_vector_is_one_problem():
    # The rest of [x, 0, 0] with the default's 0 in place of x would be the target itself.
    assert only_problem("camera: {eye: [x, 0, 0]}") == (
        "s.yaml:1:16: camera.eye[0]: expected a number, got 'x' "
        "(a plain number such as 0.5, without quotes)"
    )


def test_an_infinite_integer_is_called_not_finite():
    assert only_problem("window: {size: [.inf, 800]}") == (
        "s.yaml:1:17: window.size[0]: expected a finite number, got inf "
        "(NaN and infinity are not allowed)"
    )


BEYOND_A_FLOAT = "expected a finite number, got an integer too large for a float"
FLOAT_RANGE = "(numbers must lie between -1.8e308 and 1.8e308)"


@pytest.mark.parametrize(
    ("text", "where"),
    [
        (f"camera: {{fov_y: {'9' * 400}}}", "1:17: camera.fov_y"),
        (f"camera: {{eye: [-{'9' * 309}, 0, 0]}}", "1:16: camera.eye[0]"),
        (f"window: {{size: [{'9' * 400}, 800]}}", "1:17: window.size[0]"),
        (f"objects: [{{shape: egg, resolution: 0x{'f' * 4000}}}]", "1:36: objects[0].resolution"),
        (f"lights: [{{orbit: {{radius: {'9' * 5000}}}}}]", "1:27: lights[0].orbit.radius"),
    ],
    ids=["309+ digits", "negative", "integer key", "hex", "past Python's 4300 digits"],
)
def test_an_integer_beyond_a_float_is_a_located_problem(text: str, where: str):
    assert only_problem(text) == f"s.yaml:{where}: {BEYOND_A_FLOAT} {FLOAT_RANGE}"


def test_an_integer_beyond_a_float_in_an_override_is_a_located_problem():
    override = f"camera.fov_y={'9' * 400}"
    assert only_problem(TWO, override) == (
        f"--set #1: camera.fov_y: {BEYOND_A_FLOAT} {FLOAT_RANGE}"
    )


def test_an_integer_too_long_to_print_is_described_without_its_digits():
    assert only_problem(f"title: 0x{'f' * 4000}") == (
        "s.yaml:1:8: title: expected a non-empty string, got an integer too large for a float "
        '(e.g. "Egg lit by two lights")'
    )


def test_a_control_character_is_located():
    assert only_problem("title: a\x01b\n").startswith(
        "s.yaml:1:9: character U+0001 is not allowed in YAML"
    )


def test_override_with_a_control_character_or_no_key_is_a_problem_not_a_crash():
    assert "not valid YAML" in only_problem(TWO, "title=\x01")
    assert only_problem(TWO, ".=1") == "--set #1: '.' names no key to set"


def test_override_through_an_alias_changes_only_that_place():
    text = """\
    objects:
      - {name: a, shape: egg, position: &p [0, 0, 0]}
      - {name: b, shape: egg, position: *p}
    """
    a, b = load(text, "objects.b.position[0]=9").objects
    assert (a.position, b.position) == ((0, 0, 0), (9, 0, 0))


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero on this platform")
def test_an_endless_file_is_refused_not_read_to_the_end():
    with pytest.raises(SceneError, match="over the 1,000,000-byte limit"):
        load_scene("/dev/zero")


@pytest.mark.parametrize(
    ("text", "where", "hint"),
    [
        ("window:\n\tsize: [10, 10]\n", "2:1", "YAML indents with spaces"),
        ("title: Egg: lit\n", "1:11", 'quote a value that has ": " in it'),
        ("lights:\n  - {color: [1, 1, 0}\n", "2:21", "is the bracket at line 2, column 13 closed?"),
        ("lights:\n  - name: a\n   orbit: {}\n", "3:4", "check this line's indentation"),
    ],
    ids=["tab", "colon", "bracket", "indent"],
)
def test_the_usual_syntax_errors_get_a_hint(text: str, where: str, hint: str):
    message = only_problem(text)
    assert message.startswith(f"s.yaml:{where}: YAML syntax error: ")
    assert message.endswith(")") and f"({hint}" in message


def test_every_problem_has_a_hint():
    # SCENE_FORMAT.md: every mistake names file, line, column, key path and a hint.
    texts = [
        "camera: {eye: [0, 0, x], near: .nan, up: 1}",
        "lighting: {attenuate_ambient: 2, model: 3}",
        "title: [a]",
        "materials: [1]",
        "materials: {m: 1}",
        "objects: {a: 1}",
        "objects: [{shape: egg, resolution: 2.5, material: [1]}]",
        "lights: [{orbit: 5, control: {button: left, degrees_per_pixel: 0}}]",
        "lights: [{orbit: {radius: 1}, control: {button: left, degrees_per_pixel: 0}}]",
        "window: radius:10",
        "camera: {eye: [0, 0, 0], target: [0, 0, 0]}",
        "lights: 5",
        "camera: {<<: 5}",
    ]
    for text in texts:
        for problem in problems(text + "\n"):
            assert problem.endswith(")"), f"no hint: {problem}"


def test_a_file_with_a_cyclic_alias_is_refused():
    message = only_problem("objects: &a [{shape: egg, children: *a}]\n")
    assert message.startswith("s.yaml:1:10: document contains itself through an alias; refused (")


def test_given_names_stops_on_a_cyclic_node_graph():
    # compose() refuses such a graph; the readers must not depend on that to finish.
    objects = yaml.compose("&a [{name: e, children: *a}]")
    assert given_names(objects, nested="children") == {"e"}


def test_merge_keys_stop_on_a_cyclic_node_graph():
    mapping = yaml.compose("&a {<<: *a, x: 1}")
    assert [(k.value, v.value) for k, v in yamltree.mapping_items(mapping)] == [("x", "1")]


@pytest.mark.parametrize(
    "camera",
    [
        "{eye: [1e300, 0, 0], up: [0, 1, 0]}",
        "{eye: [1e-300, 0, 0], up: [0, 1, 0]}",
        "{up: [0, 1e-300, 0]}",
        "{up: [0, 1e300, 1e300]}",
    ],
    ids=["far eye", "near eye", "tiny up", "huge up"],
)
def test_up_across_the_view_is_accepted_at_any_scale(camera: str):
    assert load(f"camera: {camera}\n").camera.up != (0, 0, 0)


@pytest.mark.parametrize(
    "camera",
    [
        "{up: [0, 0, 1e-300]}",
        "{up: [0, 0, 1e300]}",
        "{up: [1e-300, 0, 1]}",
    ],
    ids=["tiny up", "huge up", "nearly along"],
)
def test_up_along_the_view_is_parallel_at_any_scale(camera: str):
    message = only_problem(f"camera: {camera}\n")
    assert "camera.up: up is parallel to the view direction (eye - target)" in message


def test_an_eye_and_target_further_apart_than_a_float_are_refused():
    """The camera orbits its target at |eye - target|, so that distance must be a float."""
    message = only_problem("camera: {eye: [1.7e308, 0, 0], target: [-1.7e308, 0, 0]}\n")
    assert message == (
        "s.yaml:1:15: camera.eye: eye and target are further apart than a float can hold "
        "(keep |eye - target| below about 1.8e308, e.g. move the target nearer)"
    )


def test_a_list_as_a_key_in_a_merged_mapping_is_a_problem_not_a_crash():
    assert only_problem("camera: {<<: {[1]: 2}, fov_y: 3}\n") == (
        "s.yaml:1:15: camera: a key must be a plain name (e.g. color: [1, 1, 1])"
    )


def test_an_unknown_name_in_a_set_of_a_named_mapping_is_an_error():
    scene = Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml"
    with pytest.raises(SceneError) as caught:
        load_scene(scene, overrides=["materials.nosuch.shininess=30"])
    (problem,) = caught.value.problems
    assert problem.file == "--set #1"  # the option, as every --set problem is placed
    assert problem.message == "no material named 'nosuch'"
    assert "white_shiny" in problem.hint
    shiny = load_scene(scene, overrides=["materials.white_shiny.shininess=30"])
    assert shiny.objects[0].material.shininess == 30


def test_a_bracket_never_closed_is_placed_at_the_bracket_not_the_files_end():
    text = "title: x\nlights: [{name: a, color: [1, 1, 0]\n\n\n# more lines\n\n"
    with pytest.raises(SceneError) as caught:
        load_scene_text(text, "s.yaml")
    (problem,) = caught.value.problems
    assert (problem.line, problem.column) == (2, 10)  # the `{`, not line 7
    assert "never closed" in problem.hint


NESTED = """\
objects:
  - name: spinner
    spin: {axis: [0, 1, 0], speed: 30}
    children:
      - name: arm
        children:
          - {name: egg, shape: egg, resolution: 16}
      - {name: pot, shape: teapot}
lights: [{name: blue, position: [0, 0, 10]}]
"""


def test_override_by_name_reaches_a_nested_object():
    """Names are unique across the scene: `objects.egg` is the egg wherever it hangs."""
    scene = load(NESTED, "objects.egg.normals=none", "objects.pot.size=2",
                 "objects.arm.position=[1, 0, 0]")  # fmt: skip
    spinner = scene.objects[0]
    arm, pot = spinner.children
    assert arm.children[0].shape.normals == "none" and arm.children[0].shape.resolution == 16
    assert pot.shape.size == 2 and tuple(arm.position) == (1, 0, 0)


def test_override_to_a_missing_nested_name_lists_the_names_below():
    assert only_problem(NESTED, "objects.eg.normals=none") == (
        "--set #1: objects.eg: no item 'eg' in this list (it has 1 item, named spinner; "
        "below them arm, egg, pot)"
    )


def test_a_bare_egg_is_centred_at_the_origin_where_the_orbits_are():
    """The egg's formula spans y 0..10: with no position it is placed at [0, -5, 0], so its
    middle is at the origin; a position given (as every seed scene gives) is kept."""
    import numpy as np

    bare = load("objects: [{shape: egg}]\nlights: [{orbit: {radius: 10}}]\n")
    assert bare.objects[0].position == (0.0, -5.0, 0.0)
    (item,) = bare.draw_items()
    points = item.node.shape.build(np.float64).positions
    world = (item.model_matrix @ np.c_[points, np.ones(len(points))].T).T[:, :3]
    assert world[:, 1].min() == pytest.approx(-5) and world[:, 1].max() == pytest.approx(5)
    given = load("objects: [{shape: egg, position: [0, 0, 0]}, {shape: teapot}]\n"
                 "lights: [{position: [0, 0, 10]}]\n")  # fmt: skip
    assert [o.position for o in given.objects] == [(0.0, 0.0, 0.0), (0.0, 0.0, 0.0)]
