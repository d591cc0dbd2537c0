"""`eggscene grade` end to end: each file in a worker process, the exit codes, --json, a
file that takes too long or does not compile reported with its reason and the others
graded, --gradescope and the autograder run on a fake /autograder tree."""

from __future__ import annotations

import html
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("eggscene.gl.headless", reason="pyglet's OpenGL (EGL) cannot be loaded here")
from eggscene.cli import main  # noqa: E402
from eggscene.grade.mistakes import IDS  # noqa: E402
from eggscene.grade.runner import grade_files  # noqa: E402

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"
GOOD = CORPUS / "correct" / "plain.glsl"
AMBIENT = CORPUS / "mistakes" / "ambient.plain.glsl"
KEYS = {"file", "passed", "score", "findings", "error"}
FINDING_KEYS = {"mistake", "message", "scene", "light", "pixel", "expected", "got"}


def _broken(tmp_path: Path) -> Path:
    path = tmp_path / "my_light.glsl"
    path.write_text("vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n"
                    "    return m.kd * dot(N, L);\n}\n")
    return path


def test_json_gives_one_object_per_file_and_exit_1_when_any_fails(capsys, tmp_path):
    broken = _broken(tmp_path)
    status = main(["grade", "--json", str(GOOD), str(AMBIENT), str(broken)])
    assert status == 1
    good, ambient, bad = json.loads(capsys.readouterr().out)
    assert set(good) == set(ambient) == set(bad) == KEYS
    assert good["passed"] and good["score"] == 100 and good["findings"] == []
    assert not ambient["passed"] and 0 < ambient["score"] < 100
    assert ambient["findings"][0]["mistake"] == "ambient"
    assert set(ambient["findings"][0]) == FINDING_KEYS
    assert not bad["passed"] and bad["score"] == 0
    assert "my_light.glsl:3: " in bad["error"] and "L' undeclared" in bad["error"]


def test_exit_0_when_every_file_passes(capsys):
    assert main(["grade", str(GOOD), str(CORPUS / "correct" / "helpers.glsl")]) == 0
    assert capsys.readouterr().out.count("passed (score 100)") == 2


def test_a_wrong_signature_is_a_located_error(capsys, tmp_path):
    path = tmp_path / "wrong.glsl"
    path.write_text("vec3 light_term(vec3 P, vec3 N)\n{\n    return N;\n}\n")
    assert main(["grade", "--json", str(path)]) == 1
    (result,) = json.loads(capsys.readouterr().out)
    assert result["error"].startswith("wrong.glsl:1: no function vec3 light_term(Light light")


def test_a_file_over_the_time_limit_is_stopped_and_the_others_graded():
    slow, good = grade_files([str(AMBIENT), str(GOOD)], time_limit=0.05)
    assert "stopped after 0.05 s" in slow.result["error"]
    assert not slow.result["passed"]
    # the second is graded afresh, in a process of its own
    assert "stopped" in good.result["error"]  # the same limit: too short for any file
    (again,) = grade_files([str(GOOD)])
    assert again.result["passed"]


def test_a_crashing_worker_is_reported_with_its_reason(monkeypatch):
    from eggscene.grade import runner

    monkeypatch.setattr(runner, "MEMORY_LIMIT", 64 << 20)  # too little to import numpy
    (crashed,) = runner.grade_files([str(GOOD)])
    assert crashed.result["error"].startswith(f"{GOOD}: the grader's process")


def test_gradescope_results_have_a_test_per_mistake_class(tmp_path, capsys):
    out = tmp_path / "results.json"
    assert main(["grade", "--gradescope", str(out), str(AMBIENT)]) == 1
    results = json.loads(out.read_text())
    assert [t["name"] for t in results["tests"]] == list(IDS)
    failed = [t["name"] for t in results["tests"] if t["status"] == "failed"]
    assert failed[0] == "ambient" or "ambient" in failed
    assert results["score"] == pytest.approx(100 * (len(IDS) - len(failed)) / len(IDS), abs=1)


def test_the_output_may_not_replace_a_graded_file(tmp_path):
    copy = tmp_path / "a.glsl"
    shutil.copy(GOOD, copy)
    assert main(["grade", "--gradescope", str(copy), str(copy)]) == 2
    assert copy.read_text() == GOOD.read_text()


def test_the_autograder_grades_a_fake_autograder_tree(tmp_path, capsys):
    source = tmp_path / "source"
    assert main(["grade", "--autograder", str(source)]) == 0
    assert os.access(source / "run_autograder", os.X_OK)
    # what setup.sh installs: tests/gl/test_grade_autograder.py runs it on stubs
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    shutil.copy(AMBIENT, root / "submission" / "light.glsl")
    env = {**os.environ, "EGGSCENE_AUTOGRADER_ROOT": str(root),
           "EGGSCENE_AUTOGRADER_PYTHON": sys.executable}
    done = subprocess.run(["bash", str(source / "run_autograder")], env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    results = json.loads((root / "results" / "results.json").read_text())
    assert 0 < results["score"] < 100
    ambient = next(t for t in results["tests"] if t["name"] == "ambient")
    assert ambient["status"] == "failed" and "ka*Ia" in ambient["output"]


def test_the_autograder_reports_an_empty_submission(tmp_path):
    source = tmp_path / "source"
    assert main(["grade", "--autograder", str(source)]) == 0
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    env = {**os.environ, "EGGSCENE_AUTOGRADER_ROOT": str(root),
           "EGGSCENE_AUTOGRADER_PYTHON": sys.executable}
    done = subprocess.run(["bash", str(source / "run_autograder")], env=env,
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    results = json.loads((root / "results" / "results.json").read_text())
    assert results["score"] == 0 and "no .glsl" in results["output"]


def test_report_writes_a_page_per_file_with_the_pictures_and_fig_2(tmp_path, capsys):
    pytest.importorskip("matplotlib", reason="Fig. 2 is drawn with the optional matplotlib")
    folder = tmp_path / "report"
    assert main(["grade", "--report", str(folder), str(CORPUS / "mistakes" / "spot.plain.glsl"),
                 str(GOOD)]) == 1
    index = (folder / "index.html").read_text()
    assert "001-spot.plain.html" in index and "002-plain.html" in index
    page = html.unescape((folder / "001-spot.plain.html").read_text())
    for caption in ("the student's", "the reference's", "difference x4", "Fig. 2 at the pixel"):
        assert caption in page
    assert page.count("data:image/png;base64,") >= 4
    assert "passed, score 100" in (folder / "002-plain.html").read_text()
