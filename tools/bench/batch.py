"""A batch of scenes: `eggscene render A.yaml B.yaml ... -o DIR/` with 2 jobs against 1."""

from __future__ import annotations

import os
import subprocess
import tempfile
from collections.abc import Callable

from tools.bench.figures import SCENES, Result, measure
from tools.bench.startup import eggscene_command


def bench_batch(quick: bool) -> list[Result]:
    """`eggscene render A.yaml B.yaml ... -o DIR/` over every seed scene, a cold process with
    `--jobs 2` against the same with `--jobs 1` (the speed-up is 1 / ratio)."""
    runs = 1 if quick else 3
    size = "200x200" if quick else "400x400"
    scenes = sorted(str(p) for p in SCENES.glob("*.yaml"))
    with tempfile.TemporaryDirectory() as tmp:

        def batch(jobs: int) -> Callable[[], None]:
            command = [*eggscene_command(), "render", *scenes, "-o", f"{tmp}/", "--size", size,
                       "--jobs", str(jobs)]  # fmt: skip
            return lambda: subprocess.run(command, check=True, capture_output=True)

        one = measure(batch(1), runs, 1)
        two = measure(batch(2), runs, 1)
    result = Result("batch", f"batch of {len(scenes)} scenes {size}: --jobs 2", two,
                    "--jobs 1", one)  # fmt: skip
    result.extra["speed_up"] = one.median / two.median
    result.extra["cores"] = os.cpu_count()
    return [result]
