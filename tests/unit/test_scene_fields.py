"""The field tables: every key written once, with its default taken from its dataclass."""

from __future__ import annotations

import dataclasses
import math

import pytest

from eggscene.config.markdown import tables
from eggscene.scene import Camera, Light, Material, Orbit
from eggscene.scene.camera import CAMERA
from eggscene.scene.fields import Field, Number, Table, Text
from eggscene.scene.light import LIGHT, ORBIT
from eggscene.scene.material import MATERIAL


def test_a_field_for_an_attribute_the_dataclass_lacks_is_refused():
    @dataclasses.dataclass(frozen=True)
    class Thing:
        size: float = 1.0

    with pytest.raises(TypeError, match="thing.sise: Thing has no 'sise'"):
        Table("thing", Thing, (Field("sise", Number(), "a typo"),))


def test_defaults_come_from_the_dataclass():
    assert MATERIAL.default(MATERIAL.field("diffuse")) == Material().diffuse
    assert ORBIT.default(ORBIT.field("radius")) == Orbit().radius
    assert CAMERA.default(CAMERA.field("fov_y")) == Camera().fov_y == math.radians(70)
    assert CAMERA.file_default(CAMERA.field("fov_y")) == 70  # the file's degrees
    # a key no attribute holds gives its own default; an attribute the check fills has none
    assert LIGHT.field("color").name is None and LIGHT.default(LIGHT.field("color")) == (1, 1, 1)


def test_a_table_default_written_in_the_field_wins_over_the_dataclass():
    @dataclasses.dataclass(frozen=True)
    class Thing:
        size: float = 1.0

    table = Table("thing", Thing, (Field("size", Number(), "its size", default=2.0),))
    assert table.default(table.field("size")) == 2.0 and Thing().size == 1.0


def test_each_shapes_defaults_are_its_dataclasss():
    from eggscene.scene.shapes.egg import EGG, Egg
    from eggscene.scene.shapes.teapot import TEAPOT, Teapot

    assert EGG.default(EGG.field("resolution")) == Egg().resolution == 64
    assert TEAPOT.default(TEAPOT.field("resolution")) == Teapot().resolution == 8


def test_every_table_names_only_attributes_of_its_dataclass_and_documents_each_key():
    for _, table, _ in tables():
        attrs = {f.name for f in dataclasses.fields(table.cls)}
        for f in table.fields:
            assert f.name is None or f.name in attrs, (table.name, f.key)
            assert f.doc and not f.doc.endswith("."), (table.name, f.key)


def test_every_attribute_of_a_light_or_a_material_is_a_key_of_its_table():
    assert {f.name for f in LIGHT.fields} - {None} == {f.name for f in dataclasses.fields(Light)}
    assert {f.name for f in MATERIAL.fields} == {f.name for f in dataclasses.fields(Material)} - {
        "name"  # a material's name is its key in `materials`
    }
    assert LIGHT.cls is Light and isinstance(LIGHT.field("name").kind, Text)
