"""tools.normals, the command: its exit status, table, JSON, plot and progress."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from eggscene.geometry import egg
from tools import _report
from tools import normals as tool

pytest.importorskip("mpmath")


def test_an_inward_analytic_normal_fails_the_run(monkeypatch, capsys):
    original = egg.normal

    def flipped(u, v, dtype=np.float64):
        n = original(u, v, dtype)
        return np.where((np.asarray(u) > 0.5)[..., None], -n, n)

    monkeypatch.setattr(egg, "normal", flipped)
    code = tool.main(
        ["--surface", "egg", "--dtype", "float64", "--methods", "central", "--random", "8",
         "--k-max", "2", "--repeats", "1", "--timing-points", "100", "--quiet"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL egg float64" in out and "inward" in out


def test_a_slightly_tilted_analytic_normal_fails_the_tolerance(monkeypatch, capsys):
    """Outward still, but 1e-12 rad off: far past the 4-ulp tolerance (8.9e-16 rad)."""
    original = egg.normal

    def tilted(u, v, dtype=np.float64):
        n = original(u, v, dtype)
        axis = np.eye(3)[np.argmin(np.abs(n), axis=-1)]  # the least parallel to n
        side = np.cross(n, axis)
        side /= np.linalg.norm(side, axis=-1, keepdims=True)
        return (n + 1e-12 * side).astype(dtype)  # |n| = 1 + 5e-25: 1 in float64

    monkeypatch.setattr(egg, "normal", tilted)
    code = tool.main(
        ["--surface", "egg", "--dtype", "float64", "--methods", "central", "--random", "8",
         "--k-max", "2", "--repeats", "1", "--timing-points", "100", "--quiet"]
    )  # fmt: skip
    out = capsys.readouterr().out
    assert code == 1
    (fail,) = [line for line in out.splitlines() if line.startswith("FAIL")]
    assert fail.startswith("FAIL egg float64: analytic normal 1e-12 rad from the exact one")
    assert "(tolerance 8.88e-16)" in fail
    assert "inward" not in out and "fail {" not in out  # no analytic normal counted failed


def test_main_writes_json_and_exits_zero(tmp_path, capsys):
    out = tmp_path / "normals.json"
    code = tool.main(
        ["--surface", "egg", "--methods", "forward", "complex", "--random", "6", "--k-max", "3",
         "--h-min", "10", "--repeats", "1", "--timing-points", "100", "--quiet",
         "--json", str(out)]
    )  # fmt: skip
    assert code == 0
    data = json.loads(out.read_text())
    assert data["ok"] is True and data["problems"] == []
    methods = {(r["method"], r["dtype"]) for r in data["rows"]}
    assert ("complex", "float32") in methods and ("analytic", "float64") in methods
    row = next(r for r in data["rows"] if r["method"] == "forward" and r["h"] == 1e-5)
    assert row["evaluations"] == 3 and row["time_per_point"] > 0
    assert "Best step per method" in capsys.readouterr().out


SMALL_RUN = ["--methods", "central", "complex", "--random", "4", "--k-max", "2", "--h-min", "6",
             "--repeats", "1", "--timing-points", "50"]  # fmt: skip


def test_main_draws_the_plot(tmp_path):
    path = tmp_path / "x.png"
    assert tool.main([*SMALL_RUN, "--quiet", "--plot", str(path)]) == 0
    with Image.open(path) as image:
        image.verify()
    with Image.open(path) as image:
        assert image.format == "PNG"
        # both surfaces: two rows of (error against h, work-precision) panels
        assert 1000 <= image.width <= 2000 and 800 <= image.height <= 1600


def test_main_shows_progress_on_stderr(capsys):
    assert tool.main(["--surface", "egg", "--dtype", "float64", *SMALL_RUN]) == 0
    err = capsys.readouterr().err
    total = 1 + 6 + 6  # analytic, central and complex at h = 1e-1 .. 1e-6
    assert f"normals: 1/{total} egg float64 analytic" in err
    assert f"normals: {total}/{total}" in err and f"normals: done, {total} steps" in err


def test_help_and_plot_without_matplotlib(monkeypatch, capsys):
    with pytest.raises(SystemExit) as exit_help:
        tool.main(["--help"])
    assert exit_help.value.code == 0
    assert "complex step" in capsys.readouterr().out
    monkeypatch.setattr(_report, "have_matplotlib", lambda: False)
    with pytest.raises(SystemExit) as exit_plot:
        tool.main(["--plot", "x.png"])
    assert exit_plot.value.code == 2
    assert "matplotlib" in capsys.readouterr().err
