"""Fuzzing `--set`: any KEY.PATH=VALUE either loads or is refused with located problems; no
other exception, no unbounded message (issue 16, class 1)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eggscene.config.loader import load_scene_text
from eggscene.errors import SceneError

GOOD = (Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml").read_text()
KEYS = ["lights", "objects", "camera", "window", "materials", "title", "lighting", "0", "1",
        "blue", "egg", "orbit", "azimuth", "color", "[0]", "[1]", "size", "spin", "children"]
VALUES = ["1", "-1e308", "[1, 2, 3]", "{a: 1}", "&a [*a]", "'\\ud800'", "\"\\ud800\"", "~", "",
          "[" * 300, "- 1\n- 2", "a\n---\nb", "1e999", "9" * 5000, "{shape: egg}", "!!python/x 1"]


part = st.one_of(st.sampled_from(KEYS), st.text(max_size=8),
                 st.text(alphabet="0123456789²٣", min_size=1, max_size=12))  # fmt: skip
key = st.lists(part, min_size=0, max_size=5).map(".".join)
value = st.one_of(st.sampled_from(VALUES), st.text(max_size=40))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(key, st.sampled_from(["=", "", "=="]), value), min_size=1,
                max_size=3))  # fmt: skip
def test_any_override_loads_or_is_a_located_problem(overrides):
    texts = [k + sep + v for k, sep, v in overrides]
    try:
        load_scene_text(GOOD, name="s.yaml", overrides=texts)
    except SceneError as error:
        assert error.problems and all(p.file for p in error.problems)
        str(error).encode("utf-8", "backslashreplace")
