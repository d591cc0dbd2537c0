"""tools.stiff: the quick run passes every case, and a wrong picture or a crash fails one."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tools import stiff


@pytest.fixture(scope="module")
def results(gl_context) -> list[stiff.Result]:
    return stiff.run(quick=True)


def test_every_extreme_case_passes(results):
    failed = [(r.name, r.figure) for r in results if not r.passed]
    assert failed == []
    groups = {r.group for r in results}
    assert groups == set(stiff.GROUPS)
    names = {r.name for r in results}
    assert {"shininess 0", "shininess 10000", "light inside the egg", "orbit elevation 90",
            "light colour 1000", "attenuation 0/0/1e-12"} <= names  # fmt: skip


def test_rendered_cases_checked_real_pixels(results):
    rendered = [r for r in results if "max_levels" in r.details]
    assert len(rendered) == len(results) - 2
    for r in rendered:
        assert r.details["nan_pixels"] == 0, r.name
        assert r.details["chosen_pixels"] >= 100, r.name
        assert r.details["max_levels"] <= stiff.MAX_LEVELS, r.name
    by_name = {r.name: r for r in rendered}
    # colours above 1 reach the float target unclamped, and the picture saturates
    assert by_name["light colour 1000"].details["float_max"] > 100
    # a light inside the convex egg lights no point of it: ambient only (0.3 * 0.1)
    assert by_name["light inside the egg"].details["float_max"] == pytest.approx(0.03, abs=1e-3)


def test_a_picture_off_the_formula_fails(gl_context, monkeypatch):
    real = stiff.headless.render

    def brighter(scene, size=None, time=0.0):
        image = real(scene, size, time).astype(np.int64)
        return np.clip(image + 3, 0, 255).astype(np.uint8)

    monkeypatch.setattr(stiff.headless, "render", brighter)
    (result,) = [r for r in stiff.run(quick=True, groups=["shininess"]) if r.name == "shininess 1"]
    assert not result.passed and "levels" in result.figure


def test_a_crash_is_a_failed_case_not_a_crashed_tool(gl_context, monkeypatch):
    def boom(scene, size=None, time=0.0, clamp=False):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(stiff.headless, "render_float", boom)
    results = stiff.run(quick=True, groups=["colour"])
    assert results and all(not r.passed for r in results)
    assert "ZeroDivisionError" in results[0].figure


def test_main_json_and_exit_status(gl_context, tmp_path, capsys):
    out = tmp_path / "stiff.json"
    assert stiff.main(["--quick", "--case", "elevation", "--quiet", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["ok"] and data["failed"] == 0 and len(data["results"]) == 6
    assert "cases pass" in capsys.readouterr().out
