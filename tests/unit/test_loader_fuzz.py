"""Random mutations of valid scenes give either a valid scene or a clean SceneError."""

from __future__ import annotations

from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eggscene import SceneError, load_scene_text
from eggscene.scene import Scene

SCENES = sorted((Path(__file__).parents[2] / "scenes").glob("*.yaml"))
DOCS = [yaml.safe_load(p.read_text()) for p in SCENES]

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.integers(-(10**400), 10**400),  # unbounded ones stay near 2**128; these pass 1.8e308
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["egg", "teapot", "left", "right", "phong", "blinn", "fixed-function"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=3)
    ),
    max_leaves=8,
)


def paths(doc: object, prefix: tuple = ()) -> list[tuple]:
    """Every place in a document: mapping keys and list indices."""
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += paths(v, (*prefix, i))
    return out


@st.composite
def mutated(draw: st.DrawFn) -> str:
    import copy

    doc = copy.deepcopy(draw(st.sampled_from(DOCS)))
    for _ in range(draw(st.integers(1, 4))):
        places = [p for p in paths(doc) if p]
        path = draw(st.sampled_from(places))
        parent = doc
        for part in path[:-1]:
            parent = parent[part]
        action = draw(st.sampled_from(["replace", "delete", "rename"]))
        key = path[-1]
        if action == "replace":
            parent[key] = draw(values)
        elif action == "delete":
            del parent[key]
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=10))] = parent.pop(key)
    return yaml.safe_dump(doc)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_scene_loads_or_fails_cleanly(text: str):
    try:
        scene = load_scene_text(text, name="m.yaml")
    except SceneError as error:
        assert error.problems
        for problem in error.problems:
            assert str(problem).startswith("m.yaml")
            assert problem.message
    else:
        assert isinstance(scene, Scene)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_loads_or_fails_cleanly(text: str):
    try:
        load_scene_text(text, name="t.yaml")
    except SceneError as error:
        assert all(str(p).startswith("t.yaml") for p in error.problems)


OVERRIDE_PATHS = [
    "lights.blue.orbit.azimuth", "lights[0].color", "lights.yellow", "objects.0.resolution",
    "objects.egg.children", "camera.eye", "camera", "window.size[1]", "lighting.preset",
    "materials.white_shiny.shininess", "title", "lights.99.name", ".", "a..b", "[0]",
]  # fmt: skip
override_text = st.one_of(
    st.builds(lambda p, v: f"{p}={v}", st.sampled_from(OVERRIDE_PATHS),
              st.text(max_size=16) | values.map(lambda v: yaml.safe_dump(v).strip())),
    st.text(max_size=30),
)  # fmt: skip


@settings(max_examples=300, deadline=None)
@given(st.lists(override_text, max_size=3))
def test_random_overrides_load_or_fail_cleanly(overrides: list[str]):
    try:
        load_scene_text(SCENES[-1].read_text(), name="o.yaml", overrides=overrides)
    except SceneError as error:
        assert error.problems
        assert all(p.message for p in error.problems)
