"""How closely an exported program draws what eggscene draws: build it, run it with
`--snapshot` on an X display, and compare its frame with `eggscene render` of the scene set
to what OpenGL 1.x draws (`gl1.nearest_settings`), on the CPU reference's interior pixels
(`eggscene.cpu.reference.Frame.interior`: away from silhouettes, where two rasterisers'
coverage rules differ).

Used by `python -m tools.export_agreement` (the README's table) and the tests; the caller
supplies the display (an Xvfb, `tools.xscreen.start_xvfb`).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eggscene.config.loader import load_scene
from eggscene.export import gl1

COMPILE = ("cc", "-std=c99", "-O1")  # then the source, -o, the program and LIBRARIES
LIBRARIES = ("-lglut", "-lGLU", "-lGL", "-lm")


class ProgramFailed(RuntimeError):
    """A program could not be written, built or run; the message says which and why."""


@dataclass(frozen=True)
class Agreement:
    """Levels of 255 between a program's frame and eggscene's, over `pixels` interior pixels
    (all channels of each): the share within 1 level, the largest difference, and the share
    of pixels whose coverage differs (drawn by one and not the other)."""

    pixels: int
    within_one: float
    worst: int
    coverage: float

    @property
    def meets_goal(self) -> bool:
        """The goal: 99 % within 1 level, none over 3."""
        return self.within_one >= 0.99 and self.worst <= 3


def export(scene_path: str | Path, output: Path, overrides: list[str]) -> None:
    """`eggscene export SCENE -o OUTPUT --set ...`, in this process; ProgramFailed with its
    stderr when it refuses."""
    import contextlib
    import io

    from eggscene.cli import main

    args = ["export", str(scene_path), "-o", str(output)]
    for setting in overrides:
        args += ["--set", setting]
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status = main(args)
    if status != 0:
        raise ProgramFailed(f"eggscene export {scene_path} failed ({status}):\n{err.getvalue()}")


def build(source: Path) -> list[str]:
    """The command that runs the program `source` (.c: compiled beside it; .py: this
    Python)."""
    if source.suffix == ".py":
        return [sys.executable, str(source)]
    program = source.with_suffix("")
    compiler = shutil.which(COMPILE[0])
    if compiler is None:
        raise ProgramFailed("no C compiler (cc): apt install gcc")
    done = subprocess.run([compiler, *COMPILE[1:], str(source), "-o", str(program),
                           *LIBRARIES], capture_output=True, text=True)  # fmt: skip
    if done.returncode != 0:
        raise ProgramFailed(f"cc {source.name} failed:\n{done.stderr}")
    return [str(program)]


def snapshot(command: list[str], output: Path, display: str, time: float | None = None,
             timeout: float = 120) -> np.ndarray:  # fmt: skip
    """Run `command --snapshot OUTPUT` on `display`: its frame, (H, W, 3) uint8, top row
    first."""
    from PIL import Image

    env = {**os.environ, "DISPLAY": display}
    env.pop("WAYLAND_DISPLAY", None)
    extra = ["--time", repr(time)] if time is not None else []
    try:
        done = subprocess.run([*command, "--snapshot", str(output), *extra], env=env,
                              capture_output=True, text=True, timeout=timeout)  # fmt: skip
    except subprocess.TimeoutExpired:
        raise ProgramFailed(f"{command[-1]} did not finish in {timeout} s") from None
    if done.returncode != 0 or not output.exists():
        raise ProgramFailed(f"{' '.join(command)} --snapshot failed ({done.returncode}):\n"
                            f"{done.stderr}")  # fmt: skip
    with Image.open(output) as image:
        return np.asarray(image.convert("RGB"))


def reference_scene(scene_path: str | Path, overrides: list[str]) -> object:
    """The scene as `eggscene render` draws what the program draws: with `overrides`, then
    the export's nearest settings."""
    scene = load_scene(scene_path, overrides=overrides)
    return load_scene(scene_path, overrides=[*overrides, *gl1.nearest_settings(scene)])


def compare(frame: np.ndarray, scene: object, time: float = 0.0) -> Agreement:
    """`frame` against eggscene's GPU render of `scene` (already set to what GL 1.x draws),
    over the CPU reference's interior pixels."""
    from eggscene.cpu import reference
    from eggscene.gl import headless

    size = tuple(scene.window.size)
    ours = headless.render(scene, size=size, time=time).astype(int)
    drawn = reference.render_frame(scene, size, time)
    if frame.shape != ours.shape:
        raise ProgramFailed(f"the program's frame is {frame.shape[1]}x{frame.shape[0]}, "
                            f"eggscene's {ours.shape[1]}x{ours.shape[0]}")  # fmt: skip
    difference = np.abs(frame.astype(int) - ours).max(axis=2)[drawn.interior]
    background = np.asarray(scene.window.background) * 255
    theirs_covered = (np.abs(frame.astype(float) - background).max(axis=2) > 1.5)
    ours_covered = (np.abs(ours.astype(float) - background).max(axis=2) > 1.5)
    return Agreement(
        pixels=int(drawn.interior.sum()),
        within_one=float((difference <= 1).mean()) if difference.size else 1.0,
        worst=int(difference.max()) if difference.size else 0,
        coverage=float(np.mean(theirs_covered != ours_covered)),
    )
