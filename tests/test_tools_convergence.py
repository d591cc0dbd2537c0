"""tools.convergence: a small sweep converges, shading modes rank as expected, a verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eggscene.loader import load_scene
from tools import convergence

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "two_lights.yaml"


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
    assert "no resolution" in why


def test_main_prints_table_and_json(gl_context, tmp_path, capsys):
    out = tmp_path / "conv.json"
    code = convergence.main([str(SCENE), "--size", "64", "--resolutions", "16", "64",
                             "--shadings", "phong", "--reference-resolution", "128",
                             "--repeats", "1", "--quiet", "--json", str(out)])  # fmt: skip
    assert code == 0
    data = json.loads(out.read_text())
    assert data["recommended"] == 64 and len(data["rows"]) == 2
    assert "Recommended:" in capsys.readouterr().out


def test_scene_without_an_egg_is_a_usage_error(tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        convergence.main([str(SCENE.parent / "teapot.yaml")])
    assert exit_info.value.code == 2
