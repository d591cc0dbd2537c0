"""docs/eggscene.schema.json: generated from the field tables, a valid draft 2020-12 schema
that every shipped scene passes and that refuses what one key at a time can refuse."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from eggscene import SceneError, load_scene_text
from eggscene.config.markdown import tables
from eggscene.config.schema import schema, schema_text
from eggscene.scene.scene import SCENE

ROOT = Path(__file__).resolve().parents[2]
SCENES = sorted((ROOT / "scenes").glob("*.yaml"))
VALIDATOR = jsonschema.Draft202012Validator(schema())
MODELINE = "# yaml-language-server: $schema=../docs/eggscene.schema.json\n"


def errors(doc: object) -> list[str]:
    return [e.message for e in VALIDATOR.iter_errors(doc)]


def test_the_committed_schema_is_what_the_tables_give():
    committed = (ROOT / "docs" / "eggscene.schema.json").read_text(encoding="utf-8")
    assert committed == schema_text(), "regenerate: eggscene schema -o docs/eggscene.schema.json"


def test_it_is_a_valid_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(schema())
    assert json.loads(schema_text())["$schema"].endswith("/draft/2020-12/schema")


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_shipped_scene_validates_and_points_editors_at_the_schema(path: Path):
    text = path.read_text(encoding="utf-8")
    assert text.startswith(MODELINE)
    assert errors(yaml.safe_load(text)) == []


def two_lights() -> dict:
    return yaml.safe_load((ROOT / "scenes" / "two_lights.yaml").read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    "change",
    [
        lambda d: d.update(colour=1),  # unknown top-level key
        lambda d: d["lights"][0].update(colour=[1, 1, 1]),  # unknown nested key
        lambda d: d["lights"][0]["orbit"].update(radius=0),  # exclusive minimum
        lambda d: d["camera"].update(fov_y=180),  # exclusive maximum
        lambda d: d["window"].update(size=[800]),  # a list of the wrong length
        lambda d: d["window"].update(size=[800.5, 600]),  # not an integer
        lambda d: d["lighting"].update(model="phongg"),  # not an option
        lambda d: d["objects"][0].update(size=2),  # the teapot's key on an egg
        lambda d: d["objects"][0].update(resolution=2),  # below the egg's own minimum
        lambda d: d["objects"].append({"name": "g", "resolution": 8}),  # a shape key, no shape
        lambda d: d["lights"][0]["control"].pop("button"),  # a required key
        lambda d: d["lights"][0]["control"].update(degrees_per_pixel=0),  # must not be 0
        lambda d: d["objects"][0].update(scale=0),  # a zero scale
        lambda d: d["objects"][0].update(rotation={"axis": [0, 0, 0]}),  # a zero axis
        lambda d: d["materials"]["white_shiny"].update(diffuse=[1, -1, 1]),  # below 0
        lambda d: d.update(title=""),  # an empty string
        lambda d: d["lights"].extend([{"name": f"l{i}"} for i in range(7)]),  # nine lights
    ],
)
def test_what_the_schema_refuses_the_loader_refuses_too(change):
    doc = two_lights()
    assert errors(doc) == []
    changed = copy.deepcopy(doc)
    change(changed)
    assert errors(changed), "the schema accepts it"
    with pytest.raises(SceneError):
        load_scene_text(yaml.safe_dump(changed), name="changed.yaml")


def test_a_teapot_takes_its_own_range_and_size():
    doc = {"objects": [{"shape": "teapot", "resolution": 2, "size": 3}], "lights": []}
    assert errors(doc) == []
    load_scene_text(yaml.safe_dump(doc))


def test_every_key_of_every_table_is_described():
    found = schema()
    for _, table, variant in tables():
        node = found if table is SCENE else found["$defs"].get(table.name)
        if variant:  # an option's keys live in its parent's properties and branches
            node = found["$defs"]["object"]
        assert node["description"] and node["additionalProperties"] is False, table.name
        for f in table.fields:
            assert node["properties"][f.key]["description"], f"{table.name}.{f.key}"


# Each rule between keys that the schema states, as a light (or an egg) that breaks it: the
# schema and the loader must both refuse it, and both accept the same light mended.
BETWEEN_KEYS = [
    ({"color": [1, 1, 1], "diffuse": [1, 0, 0]}, {"diffuse": [1, 0, 0]}),
    ({"color": [1, 1, 1], "specular": [1, 0, 0]}, {"specular": [1, 0, 0]}),
    ({"position": [0, 0, 5], "orbit": {"radius": 5}}, {"orbit": {"radius": 5}}),
    ({"position": [0, 0, 5], "control": {"button": "left"}},
     {"orbit": {"radius": 5}, "control": {"button": "left"}}),
    ({"type": "directional", "position": [0, 0, 5]}, {"type": "directional"}),
    ({"type": "directional", "attenuation": {"linear": 0.1}}, {"type": "directional"}),
    ({"type": "directional", "direction": [0, 0, -1], "orbit": {"radius": 5}},
     {"type": "directional", "orbit": {"radius": 5}}),
    ({"type": "point", "direction": [0, 0, -1]}, {"type": "point"}),
    ({"type": "point", "spot": {"cutoff": 20}}, {"type": "spot", "spot": {"cutoff": 20}}),
]


def _scene(light: dict, egg: dict | None = None) -> dict:
    return {"objects": [{"shape": "egg", **(egg or {})}], "lights": [light]}


@pytest.mark.parametrize(("broken", "mended"), BETWEEN_KEYS)
def test_each_rule_between_keys_the_schema_states_is_the_loaders_too(broken, mended):
    assert errors(_scene(broken)), f"the schema lets {broken} through"
    with pytest.raises(SceneError):
        load_scene_text(yaml.safe_dump(_scene(broken)))
    assert errors(_scene(mended)) == []
    load_scene_text(yaml.safe_dump(_scene(mended)))


def test_an_odd_egg_resolution_is_refused_by_the_schema_as_by_the_loader():
    odd, even = _scene({}, {"resolution": 63}), _scene({}, {"resolution": 64})
    assert errors(odd) and errors(even) == []
    with pytest.raises(SceneError):
        load_scene_text(yaml.safe_dump(odd))


def test_the_reference_says_which_rules_only_check_knows():
    text = (ROOT / "docs" / "scene-format.md").read_text(encoding="utf-8").replace("\n", " ")
    said = text.split("The editor's schema says ")[1:]
    assert any("position or orbit, not both" in part.split("the rest")[0] for part in said)
    assert any("an even resolution" in part.split("the rest")[0] for part in said)
    assert "the rest only `eggscene check` knows" in text
    assert "Only `eggscene check` knows these (JSON Schema cannot say them)" in text  # far > near
