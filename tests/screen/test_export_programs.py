"""The exported C and Python programs, built and run under Xvfb (issue 27): each snapshot is
`eggscene render` of the scene set to what OpenGL 1.x draws, on interior pixels (99 % within
1 level of 255, none over 3), for every shipped scene and each light type and option
(`tools.export_agreement.all_cases`); the C compiles warning-free; the mouse moves the bound
light. ``pytest -s`` prints the figures."""

from __future__ import annotations

import shutil
import subprocess
import time

import numpy as np
import pytest

from tools import export_agreement, xscreen
from tools import program_agreement as agreement

NEEDS = pytest.mark.skipif(
    shutil.which("Xvfb") is None or shutil.which("cc") is None,
    reason="Xvfb and a C compiler are needed (apt install xvfb gcc freeglut3-dev)",
)
pytestmark = NEEDS
CASES = export_agreement.all_cases()
SIZE = 128  # a side: the run stays short on two shared cores


@pytest.fixture(scope="module")
def display():
    server, name = xscreen.start_xvfb("640x480x24")
    yield name
    xscreen.stop(server)


@pytest.fixture(scope="module")
def programs(tmp_path_factory, gl_context):
    """Every case exported to .c (built once, here) and .py: {(case, language): (command,
    scene file, overrides, folder)}."""
    root = tmp_path_factory.mktemp("programs")
    out = {}
    for case in CASES:
        folder = root / case.name
        folder.mkdir()
        scene = case.scene_file(folder)
        overrides = [*case.overrides, f"window.size=[{SIZE}, {SIZE}]"]
        for language in export_agreement.LANGUAGES:
            source = folder / f"{case.name}.{language}"
            agreement.export(scene, source, overrides)
            out[case.name, language] = (agreement.build(source), scene, overrides, folder)
    return out


@pytest.mark.parametrize("language", export_agreement.LANGUAGES)
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_program_draws_what_eggscene_draws(programs, display, case, language):
    command, scene, overrides, folder = programs[case.name, language]
    frame = agreement.snapshot(command, folder / f"{language}.ppm", display, case.time)
    assert frame.shape == (SIZE, SIZE, 3)
    result = agreement.compare(frame, agreement.reference_scene(scene, overrides),
                               case.time or 0.0)  # fmt: skip
    print(f"\n  {case.name}.{language}: {result.pixels} interior px, "
          f"{100 * result.within_one:.2f} % within 1, worst {result.worst}")
    assert result.pixels > 300
    assert result.coverage < 0.01  # the same pixels drawn, but for a rim of silhouette
    assert result.meets_goal, result


def test_the_comparison_can_fail(programs, display):
    # Against the scene as written (phong, per pixel) the program, blinn and gouraud as
    # OpenGL 1.x draws, is visibly different: the comparison must tell.
    command, scene, overrides, folder = programs["two_lights", "c"]
    frame = agreement.snapshot(command, folder / "fail.ppm", display)
    result = agreement.compare(frame, agreement.load_scene(scene, overrides=overrides))
    assert not result.meets_goal and result.worst > 10


def test_the_c_compiles_without_a_warning(programs):
    for (name, language), (_, _, _, folder) in programs.items():
        if language == "c":
            done = subprocess.run(
                ["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-fsyntax-only",
                 str(folder / f"{name}.c")], capture_output=True, text=True)  # fmt: skip
            assert done.returncode == 0 and not done.stderr, (name, done.stderr)


def test_the_mouse_drags_its_own_light(programs, display):
    # two_lights: the left button drags the blue light, the right one the yellow light
    command, _, _, folder = programs["two_lights", "c"]
    process = subprocess.Popen(command, env=xscreen.display_env(display),
                               stderr=subprocess.PIPE)  # fmt: skip
    try:
        def alive() -> None:
            if process.poll() is not None:
                raise AssertionError(f"the program exited: {process.stderr.read()}")

        window = xscreen.find_window(display, "Egg lit by two coloured lights", alive=alive)
        box = xscreen.geometry(display, window)
        take = lambda: xscreen.grab(display, box)  # noqa: E731
        before = xscreen.wait_for_grab(take, lambda im: im.max() > 50, 20, alive=alive)
        assert before is not None
        x, y = box[0] + SIZE // 2, box[1] + SIZE // 2
        drags = {}
        for button in (1, 3):  # left, right
            xscreen.xdotool(display, "mousemove", x, y, "mousedown", button)
            for step in range(1, 9):
                xscreen.xdotool(display, "mousemove", x + 10 * step, y)
                time.sleep(0.02)
            xscreen.xdotool(display, "mouseup", button)
            after = xscreen.wait_for_grab(take, lambda im, b=before: not np.array_equal(im, b),
                                          20, alive=alive)  # fmt: skip
            assert after is not None, f"button {button} changed nothing"
            drags[button] = np.abs(after - before).sum(axis=(0, 1))  # per channel
            before = after
        blue, yellow = drags[1], drags[3]
        assert blue[2] > 10 * max(blue[0], 1)  # the blue light moved, the yellow one not
        assert yellow[0] > 10 * max(yellow[2], 1)  # and then the yellow one, not the blue
    finally:
        process.kill()
        process.wait()
        process.stderr.close()
