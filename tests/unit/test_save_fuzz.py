"""Random scene texts (CRLF or LF, flow or block orbits and points, comments, anchors that are
shared or not) and random drags: Ctrl+S either writes a file that loads as exactly the dragged
values with nothing else in its text changed but those numbers, or refuses and leaves the file
as it was. Bounded by `max_examples`; no per-example `deadline` (a timing assert)."""

from __future__ import annotations

import math
import re
import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from eggscene.app.controllers import SceneControls
from eggscene.app.input import InputMap
from eggscene.app.save import save
from eggscene.config.loader import load_scene

SCENE = (Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml").read_text()
BLUE = "    orbit: {radius: 10, azimuth: 45, elevation: 20}"
YELLOW = "    orbit: {radius: 12, azimuth: 200, elevation: -10}"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


def _block(line: str, indent: str) -> str:
    inner = line.strip()[len("orbit: {"):-1]
    return "    orbit:\n" + "".join(f"    {indent}{kv.strip()}\n" for kv in inner.split(","))[:-1]


@st.composite
def scene_texts(draw: st.DrawFn) -> str:
    text = SCENE
    if draw(st.booleans()):
        text = text.replace(BLUE, _block(BLUE, draw(st.sampled_from(["  ", "   ", "      "]))))
    if draw(st.booleans()):
        text = text.replace(YELLOW, _block(YELLOW, "  "))
    if draw(st.booleans()):
        text = text.replace("  eye: [0, 0, 20]", "  eye:\n  - 0\n  - 0   # x, y\n  - 20")
    anchor = draw(st.sampled_from(["none", "attenuation", "orbit"]))
    if anchor == "attenuation":  # shared, but nothing dragged is in it
        text = text.replace("attenuation: {", "attenuation: &att {", 1)
        last = text.rindex("attenuation: {")
        text = text[:last] + "attenuation: *att" + text[text.index("\n", last):]
    elif anchor == "orbit" and BLUE in text and YELLOW in text:
        text = text.replace(BLUE, BLUE.replace("orbit: {", "orbit: &o {")).replace(
            YELLOW, "    orbit: *o")
    if draw(st.booleans()):
        text = text.replace("\nlights:\n", "\n# the lights\nlights:   # two\n")
    return text.replace("\n", "\r\n") if draw(st.booleans()) else text


drags = st.lists(st.tuples(st.sampled_from(["left", "right", "middle"]),
                           st.integers(-40, 40), st.integers(-40, 40)), min_size=1, max_size=3)


@settings(max_examples=40, deadline=None)
@given(scene_texts(), drags)
def test_a_save_changes_exactly_the_dragged_numbers_or_nothing(text, moves):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.yaml"
        path.write_bytes(text.encode())
        controls = SceneControls.from_scene(load_scene(path))
        inputs = InputMap(controls)
        for button, dx, dy in moves:
            inputs.drag(dx, dy, [button])
        saved = save(path, text, controls)
        after = path.read_bytes().decode()
        if not saved.written:
            assert after == text, saved.message
            return
        assert NUMBER.sub("#", after) == NUMBER.sub("#", text)  # only numbers changed
        again = SceneControls.from_scene(load_scene(path))
        for name, live in controls.lights.items():
            assert again.lights[name].azimuth == live.azimuth
            # one angle: the file writes it signed (-10), a drag may leave it as 350 degrees
            turn = math.remainder(again.lights[name].elevation - live.elevation, 2 * math.pi)
            assert math.isclose(turn, 0.0, abs_tol=1e-12), (again.lights[name], live)
        assert all(math.isclose(a, b, abs_tol=1e-9)
                   for a, b in zip(again.camera.eye(), controls.camera.eye(), strict=True))
