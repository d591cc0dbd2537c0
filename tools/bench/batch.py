"""Batches: `eggscene render A.yaml B.yaml ... -o DIR/` with the default --jobs against
--jobs 1, for many small scenes and for a few large ones (and --jobs 2 forced, what the
workers alone would give)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from pathlib import Path

from tools.bench.figures import SCENES, Result, measure, timing_of
from tools.bench.startup import eggscene_command


def cases(quick: bool) -> dict[str, tuple[int, str, tuple[str, ...]]]:
    """name -> (scene copies, size, extra arguments): many small stills, a few animations."""
    frames = 8 if quick else 48
    return {"16 small scenes 200x200": (16, "200x200", ()),
            f"4 animations 400x400 x {frames} frames": (4, "400x400", ("--frames", str(frames)))}


def bench_batch(quick: bool) -> list[Result]:
    """Each case a cold process: the default --jobs and --jobs 2 against --jobs 1 (the
    speed-up is 1 / ratio), alternating."""
    runs = 1 if quick else 3
    seeds = sorted(SCENES.glob("*.yaml"))
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, (copies, size, extra) in cases(quick).items():
            scenes = _copies(seeds, copies, Path(tmp) / name.replace(" ", "_"))

            def batch(jobs: str | None, scenes: list[str] = scenes, size: str = size,
                      extra: tuple = extra) -> Callable[[], None]:  # fmt: skip
                command = [*eggscene_command(), "render", *scenes, "-o", f"{tmp}/out/",
                           "--size", size, *extra]  # fmt: skip
                command += ["--jobs", jobs] if jobs else []
                return lambda: subprocess.run(command, check=True, capture_output=True)

            one, default, two = [], [], []
            for _ in range(runs):
                one.append(measure(batch("1"), 1, 0 if quick else 1).median)
                default.append(measure(batch(None), 1, 0).median)
                two.append(measure(batch("2"), 1, 0).median)
            base = timing_of(one)
            for label, samples, goal in (("default --jobs", default, "never slower (5 % noise)"),
                                         ("--jobs 2", two, None)):  # fmt: skip
                ours = timing_of(samples)
                result = Result("batch", f"{name}: {label}", ours, "--jobs 1", base, goal,
                                ours.median <= base.median * 1.05 if goal else None)  # fmt: skip
                result.extra["speed_up"] = base.median / ours.median
                result.extra["cores"] = os.cpu_count()
                results.append(result)
    return results


def _copies(seeds: list[Path], count: int, folder: Path) -> list[str]:
    """`count` scene files cycling through the seeds, each with its own stem (its output)."""
    folder.mkdir(parents=True)
    out = []
    for i in range(count):
        seed = seeds[i % len(seeds)]
        path = folder / f"{i:02d}_{seed.name}"
        shutil.copy(seed, path)
        out.append(str(path))
    return out
