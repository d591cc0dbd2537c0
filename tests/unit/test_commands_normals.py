"""`eggscene normals SCENE`: every object's normals against their reference, on the seed
scenes; the teapot's apexes taken as limits; few points left to mpmath; the bar on a tty."""

from __future__ import annotations

import dataclasses
import io
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene import cli
from eggscene.commands import progress
from eggscene.normals import check

pytest.importorskip("mpmath")

ROOT = Path(__file__).resolve().parents[2]
GIVEN = str(ROOT / "scenes" / "egg_given_normals.yaml")
DERIVED = str(ROOT / "scenes" / "egg_parametric.yaml")
SMALL = ["--random", "20", "--quiet"]


def _run(capsys, scene: str, *extra: str) -> tuple[int, dict]:
    code = cli.main(["normals", scene, *SMALL, "--json", "-", *extra])
    return code, json.loads(capsys.readouterr().out)


def test_given_normals_egg_fails_with_the_inward_half_and_zero_poles(capsys):
    code, data = _run(capsys, GIVEN, "--set", "objects[0].children[0].resolution=16")
    assert code == 1 and data["ok"] is False
    (egg,) = data["objects"]
    assert egg["name"] == "egg" and egg["normals"] == "given"
    assert egg["points"] == 17 * 17 + 20
    assert egg["failures"]["zero"] == 3 * 17  # the rows u = 0, 1/2, 1
    assert egg["failures"]["nan"] == 0
    # u > 1/2 points inward: the grid rows 9..15 and about half the random points
    assert 7 * 17 <= egg["failures"]["inward"] <= 7 * 17 + 20
    assert egg["max"] > 3.1  # an inward normal: about pi from the exact one
    assert {"zero", "inward"} == set(egg["failed_at"])


def test_derived_egg_passes_within_a_few_ulps(capsys):
    code, data = _run(capsys, DERIVED, "--set", "objects[0].children[0].resolution=16")
    assert code == 0 and data["ok"] is True
    (egg,) = data["objects"]
    assert egg["failures"] == {"nan": 0, "zero": 0, "inward": 0}
    assert egg["max"] <= check.tolerance("parametric")
    assert egg["median"] < 1e-15
    assert len(egg["worst"]) == check.WORST and egg["worst"][0]["angle"] == egg["max"]
    # the positions alone agree with the reference: complex step to rounding, central to 1e-9
    methods = egg["methods"]
    assert methods["complex h=1e-20"]["max"] < 1e-13
    assert 1e-13 < methods["central h=1e-06"]["max"] < 1e-7


def test_a_slightly_wrong_given_formula_is_over_tolerance(tmp_path, capsys):
    """A torus whose given normal is tilted by 1e-9: outward, finite, and still caught."""
    scene = tmp_path / "t.yaml"
    text = open(str(ROOT / "scenes" / "torus.yaml")).read()
    scene.write_text(text)
    code, data = _run(capsys, str(scene), "--set", "objects[0].resolution=[16, 8]")
    assert code == 0, data
    tilted = ('["cos(2*pi*v) * cos(2*pi*u)", "sin(2*pi*v) + 1e-9", '
              '"cos(2*pi*v) * sin(2*pi*u)"]')  # fmt: skip
    code, data = _run(
        capsys,
        str(scene),
        "--set",
        "objects[0].resolution=[16, 8]",
        "--set",
        "objects[0].normals=given",
        "--set",
        f"objects[0].normal={tilted}",
    )
    (torus,) = data["objects"]
    assert code == 1 and torus["over_tolerance"] > 0, torus
    assert torus["failures"]["inward"] == 0 and 1e-11 < torus["max"] <= 1.01e-9


@pytest.mark.parametrize(("mode", "ok"), [("faceted", True), ("none", False)])
def test_meshes_are_checked_against_their_faces(capsys, mode, ok):
    code, data = _run(
        capsys,
        DERIVED,
        "--set",
        "objects[0].children[0].resolution=8",
        "--set",
        f"objects[0].children[0].normals={mode}",
    )
    (egg,) = data["objects"]
    assert (code == 0) is ok and egg["normals"] == mode
    if not ok:  # (0, 0, 1) everywhere: the half facing -z is inward
        assert egg["failures"]["inward"] > egg["points"] // 4


def test_the_heat_map_is_drawn(tmp_path, capsys):
    path = tmp_path / "heat.png"
    code = cli.main(["normals", GIVEN, *SMALL, "--set", "objects[0].children[0].resolution=16",
                     "--plot", str(path)])  # fmt: skip
    assert code == 1 and "FAIL: egg" in capsys.readouterr().out
    with Image.open(path) as image:
        pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    # the inward half in the colour map's top colour (pale yellow), the poles in cyan
    assert ((pixels[:, 0] > 230) & (pixels[:, 1] > 230) & (pixels[:, 2] < 190)).sum() > 1000
    assert ((pixels[:, 0] < 60) & (pixels[:, 1] > 200) & (pixels[:, 2] > 200)).sum() > 10


def test_an_unreadable_scene_is_exit_2(tmp_path, capsys):
    assert cli.main(["normals", str(tmp_path / "missing.yaml"), "--quiet"]) == 2
    assert "missing.yaml" in capsys.readouterr().err


def test_the_teapot_of_fig_1_passes_its_apexes_taken_as_limits(capsys):
    """The lid knob's apex row (patches 12-15, u = 0) is drawn as one vertex with normal
    (0, 1, 0): its reference is the normal at the apex, not r_v x r_u along freeglut's tiny
    loop (which turns down for 0.27 < v < 0.73 and was 16 false 'inward' normals)."""
    code, data = _run(capsys, str(ROOT / "scenes" / "teapot.yaml"))
    (teapot,) = data["objects"]
    assert code == 0 and teapot["ok"], teapot
    assert teapot["failures"] == {"nan": 0, "zero": 0, "inward": 0}
    assert teapot["max"] <= check.tolerance("teapot")


def test_a_128_step_surface_leaves_only_its_poles_and_worst_points_to_mpmath(capsys):
    """Why it takes a second, not half a minute: long double everywhere, mpmath (a
    millisecond a point) only where long double cannot decide, here the three pole rows, and
    at the points reported as the worst."""
    code, data = _run(capsys, DERIVED)
    (egg,) = data["objects"]
    assert code == 0 and egg["points"] == 129 * 129 + 20
    assert 3 * 129 <= egg["exact_points"] <= 3 * 129 + check.WORST


def test_the_command_is_installed_in_the_cli_and_works_from_any_folder(tmp_path, monkeypatch,
                                                                      capsys):  # fmt: skip
    monkeypatch.chdir(tmp_path)  # no tools/ here: the command is the package's
    assert cli.main(["normals", DERIVED, "--set", "objects[0].children[0].resolution=8",
                     "--random", "4"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "egg (parametric, normals: derived): 85 points" in out  # 9 x 9 + 4
    assert out.rstrip().endswith("OK: every object's normals are within tolerance")


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_progress_bar_is_drawn_on_a_terminal_only():
    terminal, log = _Terminal(), io.StringIO()
    for stream in (terminal, log):
        bar = progress.Bar("eggscene normals", 2, stream=stream)
        bar.step("egg")
        bar.step("teapot")
        bar.done()
    assert "eggscene normals [" + "." * 30 + "] 0/2 egg" in terminal.getvalue()
    assert "[" + "#" * 15 + "." * 15 + "] 1/2 teapot" in terminal.getvalue()
    assert terminal.getvalue().endswith("\r\x1b[K")  # cleared: the report starts clean
    assert log.getvalue() == ""


TEAPOT_SCENE = "lights: [{position: [0, 0, 10]}]\nobjects:\n  - {name: pot, shape: %s}\n"


@pytest.mark.parametrize("resolution", [8, 16])
def test_an_exported_teapot_read_back_as_a_mesh_passes(tmp_path: Path, capsys, resolution: int):
    """The file's normals are the teapot's exact ones (read back bit for bit, the triangles
    as written: the reader merges nothing with normals: file). They failed the faces' cone
    where the exact normal lies past every face: the foot's row, whose tilt is at its extreme
    (the cone now widens by the turn between neighbouring faces), and the lid's and the rim's
    open rows (judged by their side only)."""
    pytest.importorskip("trimesh")
    (tmp_path / "pot.yaml").write_text(TEAPOT_SCENE % "teapot")
    glb = tmp_path / "pot.glb"
    override = f"objects.pot.resolution={resolution}"
    assert cli.main(["export", str(tmp_path / "pot.yaml"), "--set", override, "-o", str(glb)]) == 0
    (tmp_path / "back.yaml").write_text(TEAPOT_SCENE % "mesh, file: pot.glb")
    capsys.readouterr()
    code, data = _run(capsys, str(tmp_path / "back.yaml"))
    (pot,) = data["objects"]
    assert code == 0 and pot["ok"] and pot["normals"] == "file", pot


def test_a_mesh_normal_turned_past_its_faces_still_fails():
    """The widened cone still catches a wrong normal: one interior vertex of the teapot's
    mesh turned by 1 rad (past its faces and their turn) and one flipped (inward)."""
    from eggscene.geometry import teapot

    mesh = teapot.mesh(8, dtype=np.float64)
    normals = mesh.normals.copy()
    first = check.check_mesh("pot", "mesh", "file", mesh)
    assert not first.failed.any() and (first.angles <= first.tolerance).all()
    inner = np.flatnonzero(first.tolerance < 0.5)[:2]
    a, b = inner
    axis = np.cross(normals[a], [0.0, 1.0, 0.0] if abs(normals[a][1]) < 0.9 else [1.0, 0, 0])
    axis /= np.linalg.norm(axis)
    normals[a] = normals[a] * np.cos(1.0) + np.cross(axis, normals[a]) * np.sin(1.0)
    normals[b] = -normals[b]
    bent = check.check_mesh("pot", "mesh", "file", dataclasses.replace(mesh, normals=normals))
    assert set(np.flatnonzero(bent.failed)) == {b}  # inward
    assert set(np.flatnonzero(~(bent.angles <= bent.tolerance))) == {a, b}
