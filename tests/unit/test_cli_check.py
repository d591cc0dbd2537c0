"""`eggscene check`: exit status, messages, and no GL import."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from eggscene.cli import main

ROOT = Path(__file__).parents[2]


def test_seed_scenes_check_ok(capsys):
    scenes = sorted(str(p) for p in (ROOT / "scenes").glob("*.yaml"))
    assert main(["check", *scenes]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{p}: ok" for p in scenes]


def test_three_mistakes_three_messages_status_1(tmp_path: Path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera: {fov_y: 0}\nlights: [{colour: [1, 1, 1]}]\nobjects: [{shape: eg}]\n")
    assert main(["check", str(bad)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3
    assert all(line.startswith(f"{bad}:") for line in err)
    assert "did you mean 'color'?" in err[1] and "did you mean 'egg'?" in err[2]


def test_set_is_validated(capsys):
    path = str(ROOT / "scenes" / "two_lights.yaml")
    assert main(["check", path, "--set", "lights.blue.orbit.azimuth=90"]) == 0
    assert main(["check", path, "--set", "lights.blue.orbit.radius=0"]) == 1
    assert "lights[0].orbit.radius: 0 is out of range" in capsys.readouterr().err


def test_check_never_imports_pyglet_and_prints_no_traceback(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("lights: [{name: a\n")
    code = (
        "import sys\nfrom eggscene.cli import main\n"
        f"status = main(['check', {str(ROOT / 'scenes' / 'two_lights.yaml')!r}, {str(bad)!r}])\n"
        "assert 'pyglet' not in sys.modules, 'check imported pyglet'\n"
        "raise SystemExit(status)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert "YAML syntax error" in result.stderr


def test_check_does_not_even_import_numpy():
    """Validating a file needs no arrays: a cold check is about a third faster without."""
    scenes = [str(path) for path in sorted((ROOT / "scenes").glob("*.yaml"))]
    code = (
        "import sys\nfrom eggscene.cli import main\n"
        f"status = main(['check', *{scenes!r}, '--set', 'camera.fov_y=60'])\n"
        "assert 'numpy' not in sys.modules, 'check imported numpy'\n"
        "raise SystemExit(status)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok") == len(scenes)


def test_python_m_eggscene_is_the_same_command():
    result = subprocess.run(
        [sys.executable, "-m", "eggscene", "check", str(ROOT / "scenes" / "teapot.yaml")],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0 and result.stdout.strip().endswith("teapot.yaml: ok")


def test_without_opengl_a_function_is_not_compiled_and_says_so_in_one_line(tmp_path: Path):
    """No EGL vendor at all (glvnd finds none): the scene is valid, the function could not be
    compiled here, one line says so and the status stays 0."""
    good = ROOT / "tests" / "data" / "light_term" / "correct" / "plain.glsl"
    env = {**os.environ, "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    result = subprocess.run(
        [sys.executable, "-m", "eggscene", "check", "scenes/three_light_types.yaml",
         "--set", f"lighting.function={good}"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    (line,) = result.stderr.splitlines()
    assert line.startswith("scenes/three_light_types.yaml: note: lighting.function plain.glsl "
                           "was not compiled: no offscreen OpenGL here (")
    assert result.stdout == "scenes/three_light_types.yaml: ok\n"
