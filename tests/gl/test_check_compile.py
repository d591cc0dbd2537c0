"""`eggscene check` on a scene with `lighting.function`: the scene's program compiled in a
worker process, the student's compile error located in their file and the status 1; the
checking process itself still imports neither pyglet nor numpy."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from eggscene.gl.compile_check import compile_function

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "three_light_types.yaml"
GOOD = ROOT / "tests" / "data" / "light_term" / "correct" / "plain.glsl"
BROKEN = ("vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)\n{\n"
          "    float x = 1.0;\n    return m.kd * dot(N, L) + x;\n}\n")


def _check(*args: str, stdin: str | None = None, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """`eggscene check ARGS` in a process whose modules are asserted after: no pyglet, no
    numpy in the checking process, whatever its worker loaded."""
    code = ("import sys\nfrom eggscene.cli import main\n"
            f"status = main(['check', *{list(args)!r}])\n"
            "assert 'pyglet' not in sys.modules, 'check imported pyglet'\n"
            "assert 'numpy' not in sys.modules, 'check imported numpy'\n"
            "raise SystemExit(status)\n")  # fmt: skip
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          input=stdin, cwd=cwd, timeout=180, check=False)  # fmt: skip


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    shutil.copy(SCENE, tmp_path / "scene.yaml")
    (tmp_path / "my_light.glsl").write_text(BROKEN)
    shutil.copy(GOOD, tmp_path / "good.glsl")
    return tmp_path


def test_a_compile_error_is_located_in_the_students_file_and_fails(gl_context, folder):
    done = _check("scene.yaml", "--set", "lighting.function=my_light.glsl", cwd=folder)
    assert done.returncode == 1, done.stderr
    assert "my_light.glsl:4: " in done.stderr and "`L' undeclared" in done.stderr
    assert "  > 4 |     return m.kd * dot(N, L) + x;" in done.stderr  # the line shown
    assert "Traceback" not in done.stderr and "ok" not in done.stdout


def test_a_function_that_compiles_is_ok(gl_context, folder):
    done = _check("scene.yaml", "--set", "lighting.function=good.glsl", cwd=folder)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "scene.yaml: ok\n" and done.stderr == ""


def test_every_file_is_checked_and_only_the_broken_one_fails(gl_context, folder):
    text = (folder / "scene.yaml").read_text()
    assert text.count("\nlighting:\n") == 1
    for name, function in (("broken.yaml", "my_light.glsl"), ("fine.yaml", "good.glsl")):
        (folder / name).write_text(text.replace("\nlighting:\n",
                                                f"\nlighting:\n  function: {function}\n"))
    done = _check("broken.yaml", "fine.yaml", cwd=folder)
    assert done.returncode == 1
    assert "my_light.glsl:4: " in done.stderr
    assert done.stdout == "fine.yaml: ok\n"


def test_a_scene_on_standard_input_is_compiled_too(gl_context, folder):
    done = _check("-", "--set", "lighting.function=my_light.glsl",
                  stdin=(folder / "scene.yaml").read_text(), cwd=folder)  # fmt: skip
    assert done.returncode == 1, done.stderr
    assert "my_light.glsl:4: " in done.stderr


def test_flat_shading_compiles_the_geometry_stage_with_the_function(gl_context, folder):
    # flat shading lights in the geometry stage: the error is found there too
    done = _check("scene.yaml", "--set", "lighting.function=my_light.glsl",
                  "--set", "lighting.shading=flat", cwd=folder)  # fmt: skip
    assert done.returncode == 1
    assert "GLSL compile error in the geometry stage" in done.stderr
    assert "my_light.glsl:4: " in done.stderr


def test_a_compile_over_the_time_limit_is_not_compiled_and_says_so(folder):
    compiled = compile_function(str(folder / "scene.yaml"),
                                ["lighting.function=good.glsl"], time_limit=0.01)
    assert compiled.status == "failed"
    assert compiled.message.startswith("stopped after 0.01 s")
