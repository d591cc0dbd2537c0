"""tools.stiff: the quick run passes every case, and a wrong picture or a crash fails one."""

from __future__ import annotations

import dataclasses
import json
import math
import sys

import numpy as np
import pytest
from PIL import Image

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


@pytest.mark.parametrize(
    "name",
    ["light colour 1000", "ambient 50, emission 20", "colour 1000, gouraud",
     "attenuation 1e-12/0/0", "attenuation 0/0/1e-12", "attenuation 0/1e-12/0"],
)  # fmt: skip
def test_saturated_cases_are_held_to_the_unclamped_formula(results, name):
    """The 8-bit picture is 255 on both sides here; the float image still has to match."""
    (result,) = [r for r in results if r.name == name]
    assert result.details["max_levels"] < 1e-6  # saturated: the levels check sees nothing
    assert result.details["formula_max"] > 30  # far above 1 where it is checked
    assert result.details["float_rel_error"] <= stiff.FLOAT_RTOL
    assert "unclamped rel" in result.figure


def test_an_unclamped_value_off_the_formula_fails(gl_context, monkeypatch):
    """The formula's unclamped colours 1 % brighter: the saturated cases' pictures are still
    255 on both sides, so only the float comparison can fail them."""
    real = stiff.reference.render_frame

    def brighter(scene, size=None, time=0.0, *, clamp=True, **keys):
        frame = real(scene, size, time, clamp=clamp, **keys)
        return frame if clamp else dataclasses.replace(frame, color=frame.color * 1.01)

    monkeypatch.setattr(stiff.reference, "render_frame", brighter)
    results = stiff.run(quick=True, groups=["colour"])
    assert len(results) == 5  # 1000, 50 and 20, 1000 with gouraud, 1e39, diffuse 4 by 1e38
    for r in results:
        assert not r.passed, r.name
        assert r.details["max_levels"] <= stiff.MAX_LEVELS, r.name
        if r.name == "material diffuse 4, light 1e38":
            # formula values within 1 % below float32's largest become inf brightened, which
            # the GPU's finite value there misses by inf / inf: NaN, a failure too
            assert math.isnan(r.details["float_rel_error"]), r.name
        else:
            assert r.details["float_rel_error"] == pytest.approx(0.01 / 1.01, rel=1e-3), r.name


def test_a_light_beyond_float32_is_held_to_the_formula_it_can_be_given(gl_context):
    """Colour 1e39: the GPU gets float32's largest; where the formula then overflows float32
    the float image must be inf, elsewhere within FLOAT_RTOL of it."""
    scene = stiff.load(stiff.scene_dict(64, lights=[stiff.light(color=[1e39] * 3)]))
    passed, figure, details = stiff.check_render(scene)
    assert passed, figure
    assert details["inputs_clipped"] and "clipped" in figure
    assert details["nan_pixels"] == 0 and details["float_rel_error"] <= stiff.FLOAT_RTOL


# Each a material colour of 4 and a light of 1e38: colour products of 4e38 overflow float32,
# the formula's terms need not. Capping kd * Id (and ks * Is, ka * Ia) at float32's largest
# before N.L, the specular factor or att put the float image 15 % below the formula there.
MATERIAL_TIMES_HUGE_LIGHT = {
    "diffuse": ({"diffuse": [4, 4, 4], "specular": [0, 0, 0]}, {}, {}),
    "specular": ({"diffuse": [0, 0, 0], "specular": [4, 4, 4]}, {}, {}),
    "attenuated ambient": (
        {"ambient": [4, 4, 4]},
        {"ambient": [1e38] * 3, "attenuation": {"constant": 2, "linear": 0, "quadratic": 0}},
        {"attenuate_ambient": True},
    ),
}


@pytest.mark.parametrize("term", list(MATERIAL_TIMES_HUGE_LIGHT))
def test_a_material_colour_times_a_light_near_float32s_largest_matches_the_formula(
    gl_context, term
):
    material, light, lighting = MATERIAL_TIMES_HUGE_LIGHT[term]
    lights = [stiff.light(color=[1e38] * 3, **light)]
    scene = stiff.load(stiff.scene_dict(64, material=material, lights=lights, lighting=lighting))
    passed, figure, details = stiff.check_render(scene)
    assert passed, figure
    assert not details["inputs_clipped"]  # every input fits float32; only products do not
    assert details["float_rel_error"] <= stiff.FLOAT_RTOL
    assert 1e38 < details["float_max"] < stiff.uploads.FLOAT32_MAX  # a finite value above 1e38


def test_float_relative_error():
    formula = np.array([[1e3, 0.5, 1e39]])
    drawn = np.array([[1e3, 0.5, np.inf]], dtype=np.float32)  # 1e39 overflows float32
    assert stiff.float_relative_error(drawn, formula) == 0  # and inf is what the target holds
    off = np.array([[1e3 * (1 + 2e-4), 0.5 + 3e-5, np.inf]], dtype=np.float32)
    assert stiff.float_relative_error(off, formula) == pytest.approx(2e-4, rel=1e-3)
    nan = np.array([[np.nan, 0.5, 0.5]], dtype=np.float32)
    assert np.isnan(stiff.float_relative_error(nan, formula))
    assert np.isnan(stiff.float_relative_error(np.zeros((0, 3)), np.zeros((0, 3))))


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


def test_main_draws_the_plot(gl_context, tmp_path):
    path = tmp_path / "x.png"
    assert stiff.main(["--quick", "--case", "colour", "--quiet", "--plot", str(path)]) == 0
    with Image.open(path) as image:
        image.verify()
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert 600 <= image.width <= 2000 and 200 <= image.height <= 2000


def test_main_shows_progress_on_stderr(gl_context, capsys):
    assert stiff.main(["--quick", "--case", "elevation"]) == 0
    err = capsys.readouterr().err
    assert "stiff: 1/6" in err and "stiff: 6/6" in err and "stiff: done, 6 steps" in err


def test_help_names_the_output_options(capsys):
    with pytest.raises(SystemExit) as exit_help:
        stiff.main(["--help"])
    assert exit_help.value.code == 0
    out = capsys.readouterr().out
    assert "--json" in out and "--plot" in out and "--quiet" in out


def test_without_mpmath_it_is_a_one_line_usage_error(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "mpmath", None)  # import mpmath raises ImportError
    with pytest.raises(SystemExit) as exit_info:
        stiff.main(["--quick", "--quiet"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("usage:") and "mpmath" in err[-1]
    assert [line for line in err if "mpmath" in line] == [err[-1]]
