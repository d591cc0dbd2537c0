"""Start-up: cold processes of `eggscene check` and `eggscene render`, Mesa's shader cache
off and warm, against `python -c pass`."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

from tools.bench.figures import SCENES, Result, measure


def warm_shader_cache(folder: str) -> dict[str, str | None]:
    """The environment changes for Mesa's shader cache on, kept in `folder` (this run turns
    it off everywhere else)."""
    return {"MESA_SHADER_CACHE_DISABLE": None, "MESA_SHADER_CACHE_DIR": folder}


def merged_environment(
    base: Mapping[str, str], changes: Mapping[str, str | None]
) -> dict[str, str]:
    """`base` updated by `changes`, a value None removing its name."""
    merged = {**base, **changes}
    return {k: v for k, v in merged.items() if v is not None}


def eggscene_command() -> list[str]:
    return [sys.executable, "-m", "eggscene"]


def bench_startup(quick: bool) -> list[Result]:
    runs = 3 if quick else 10
    scene = str(SCENES / "two_lights.yaml")
    python = measure(lambda: subprocess.run([sys.executable, "-c", "pass"], check=True), runs, 1)

    def check() -> None:
        subprocess.run([*eggscene_command(), "check", scene], check=True, capture_output=True)

    results = [
        Result(
            "startup",
            "eggscene check two_lights (cold process)",
            measure(check, runs, 1),
            "python -c pass",
            python,
        )
    ]
    probe = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from eggscene.cli import main; "
            f"main(['check', {scene!r}]); print('pyglet' in sys.modules)",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    imported = probe.stdout.strip().splitlines()[-1] == "True"
    results[0].goal, results[0].met = "check never imports pyglet", not imported
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "out.png")
        # Mesa's shader cache off, as everywhere in this run (a first run ever), and warm
        # (every later run of a user's: its own folder, filled by the warm-up run)
        warm = merged_environment(os.environ, warm_shader_cache(tmp))
        for label, env in (("cold process", None), ("cold process, shader cache warm", warm)):

            def render(env: dict | None = env) -> None:
                subprocess.run([*eggscene_command(), "render", scene, "-o", out],
                               check=True, capture_output=True, env=env)  # fmt: skip

            results.append(
                Result(
                    "startup",
                    f"eggscene render two_lights 800x800 ({label})",
                    measure(render, runs, 1),
                    "python -c pass",
                    python,
                )
            )
    return results
