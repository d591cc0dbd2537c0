"""tools.convergence: a small sweep converges, shading modes rank as expected, a verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from eggscene.config.loader import load_scene
from tools import convergence

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml"


@pytest.fixture(scope="module")
def rows(gl_context) -> list[convergence.Row]:
    scene = load_scene(SCENE)
    return convergence.sweep(scene, (96, 96), (8, 16, 32, 64), reference_resolution=256,
                             repeats=1)  # fmt: skip


def _by(rows, shading):
    return sorted((r for r in rows if r.shading == shading), key=lambda r: r.resolution)


def test_error_falls_with_resolution(rows):
    for shading in convergence.SHADINGS:
        means = [r.mean for r in _by(rows, shading)]
        assert all(a > b for a, b in zip(means, means[1:], strict=False)), (shading, means)
    phong = _by(rows, "phong")
    # second order: doubling N divides the error by about 4 (3 to 5 here)
    assert 2.5 < phong[-2].mean / phong[-1].mean < 6


def test_per_fragment_shading_converges_fastest(rows):
    for p, g, f in zip(_by(rows, "phong"), _by(rows, "gouraud"), _by(rows, "flat"), strict=True):
        assert p.mean < g.mean < f.mean, p.resolution


def test_recommendation_meets_the_tolerance(rows):
    chosen, reason = convergence.recommend(rows, "phong")
    assert chosen is not None and chosen.resolution in (32, 64)
    assert chosen.mean <= convergence.MEAN_LEVELS
    assert chosen.interior_max <= convergence.MAX_LEVELS
    assert f"resolution {chosen.resolution}" in reason
    none, why = convergence.recommend([r for r in rows if r.resolution <= 16], "flat")
    assert none is None and "no resolution" in why


def _row(resolution, mean, interior_max):
    return convergence.Row(resolution, "phong", mean, max=2 * interior_max,
                           interior_max=interior_max, covered=100, frame_ms=1.0,
                           triangles=8 * resolution**2)  # fmt: skip


def test_the_mean_alone_does_not_qualify():
    """A low mean with an interior pixel past the max is not within tolerance, and the
    closest row is reported as `best`, not recommended."""
    rows = [_row(8, 3.0, 9.0), _row(16, 0.4, 2.5), _row(32, 0.45, 2.1)]
    chosen, why = convergence.recommend(rows, "phong")
    assert chosen is None and "the best, 16" in why
    assert convergence.best(rows, "phong").resolution == 16
    rows.append(_row(64, 0.2, 1.0))
    chosen, _ = convergence.recommend(rows, "phong")
    assert chosen.resolution == 64


def test_main_fails_when_only_the_mean_is_met(gl_context, tmp_path, monkeypatch):
    monkeypatch.setattr(convergence, "sweep", lambda *a, **k: [_row(16, 0.4, 2.5)])
    out = tmp_path / "conv.json"
    code = convergence.main([str(SCENE), "--resolutions", "16", "--shadings", "phong",
                             "--quiet", "--json", str(out)])  # fmt: skip
    assert code == 1
    data = json.loads(out.read_text())
    assert data["recommended"] is None and data["best"]["resolution"] == 16


def test_a_sweep_of_tiny_resolutions_recommends_nothing(gl_context, tmp_path, capsys):
    out = tmp_path / "conv.json"
    code = convergence.main([str(SCENE), "--size", "48", "--resolutions", "8", "16",
                             "--shadings", "phong", "--reference-resolution", "64",
                             "--repeats", "1", "--quiet", "--json", str(out)])  # fmt: skip
    assert code == 1
    data = json.loads(out.read_text())
    assert data["recommended"] is None
    assert data["best"]["resolution"] == 16 and data["best"]["mean"] > convergence.MEAN_LEVELS
    assert "none: no resolution of phong" in data["reason"]


def test_main_prints_table_and_json(gl_context, tmp_path, capsys):
    out = tmp_path / "conv.json"
    code = convergence.main([str(SCENE), "--size", "64", "--resolutions", "16", "64",
                             "--shadings", "phong", "--reference-resolution", "128",
                             "--repeats", "1", "--quiet", "--json", str(out)])  # fmt: skip
    assert code == 0
    data = json.loads(out.read_text())
    assert data["recommended"] == 64 and data["best"] is None and len(data["rows"]) == 2
    assert "Recommended:" in capsys.readouterr().out


SMALL_RUN = [str(SCENE), "--size", "48", "--resolutions", "8", "32", "--shadings", "phong",
             "flat", "--reference-resolution", "64", "--repeats", "1"]  # fmt: skip


def test_main_draws_the_plot(gl_context, tmp_path):
    path = tmp_path / "x.png"
    convergence.main([*SMALL_RUN, "--quiet", "--plot", str(path)])
    with Image.open(path) as image:
        image.verify()
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert 800 <= image.width <= 2000 and 300 <= image.height <= 1200


def test_main_shows_progress_on_stderr(gl_context, capsys):
    convergence.main(SMALL_RUN)
    err = capsys.readouterr().err
    assert "convergence: 1/5 reference, egg 64" in err and "convergence: 5/5" in err
    assert "convergence: done, 5 steps" in err


def test_help_names_the_output_options(capsys):
    with pytest.raises(SystemExit) as exit_help:
        convergence.main(["--help"])
    assert exit_help.value.code == 0
    out = capsys.readouterr().out
    assert "--json" in out and "--plot" in out and "--quiet" in out


def test_scene_without_an_egg_is_a_usage_error(tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        convergence.main([str(SCENE.parent / "teapot.yaml")])
    assert exit_info.value.code == 2
