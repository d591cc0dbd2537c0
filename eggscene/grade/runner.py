"""Each file graded in a process of its own (`grade.worker`), one after another, with a time
limit and a memory limit: a file that loops for ever, takes minutes to compile or draw, or
crashes the driver is stopped and reported with its reason, and the other files are graded.
GLSL has no file or network access, so the limits are all a file needs."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eggscene.limits import child_limits

TIME_LIMIT = 60.0
"""Seconds a file may take, compile and draw included (a correct one takes about 2)."""

MEMORY_LIMIT = 3 << 30
"""Bytes of address space a worker may map (llvmpipe and numpy need about 1 GB)."""

OUTPUT_LIMIT = 1 << 20
"""Bytes of the worker's JSON read back: a result is a few KB."""


@dataclass
class Graded:
    """One file's `--json` object (`grader.Result.to_json`, with `seconds`) and its scenes'
    images by scene and by 'student' / 'reference' (empty unless asked for)."""

    result: dict
    pictures: dict[str, dict[str, np.ndarray]]


def grade_files(files: Sequence[str], model: str = "phong", pictures: bool = False,
                time_limit: float = TIME_LIMIT, inside: str | None = None) -> Iterator[Graded]:
    """Grade each of `files` in a worker of its own; yields as each one ends. With `inside`
    (a folder: the submission), a file that is not in it once its links are followed is not
    read: a student's symlink to a file of the autograder's (a model answer) grades nothing."""
    for file in files:
        outside = _outside(file, inside) if inside is not None else None
        if outside is not None:
            yield _failed(file, outside)
            continue
        with tempfile.TemporaryDirectory(prefix="eggscene-grade-") as folder:
            yield _grade_one(file, model, Path(folder) if pictures else None, time_limit)


def _outside(file: str, folder: str) -> str | None:
    """Why `file` is not a file of `folder` itself (its real path elsewhere), else None."""
    real, within = os.path.realpath(file), os.path.realpath(folder)
    if os.path.dirname(real) == within:
        return None
    return (f"{file}: not graded: it is {real}, outside the submission's folder {within} (a "
            "link to another file)")


def _failed(file: str, reason: str) -> Graded:
    return Graded({"file": file, "passed": False, "score": 0, "findings": [],
                   "error": reason}, {})  # fmt: skip


def _grade_one(file: str, model: str, folder: Path | None, time_limit: float) -> Graded:
    command = [sys.executable, "-m", "eggscene.grade.worker", file, "--model", model]
    if folder is not None:
        command += ["--pictures", str(folder)]
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    try:
        done = subprocess.run(command, capture_output=True, timeout=time_limit, env=env,
                              preexec_fn=child_limits(MEMORY_LIMIT), stdin=subprocess.DEVNULL,
                              check=False)  # fmt: skip
    except subprocess.TimeoutExpired:
        return _failed(file, f"{file}: stopped after {time_limit:g} s (the function loops for "
                       "ever, or takes too long to compile or draw)")
    if done.returncode != 0:
        if done.returncode < 0:
            reason = f"the grader's process was killed by {signal.Signals(-done.returncode).name}"
        else:
            reason = f"the grader's process failed (status {done.returncode})"
        last = done.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
        # past RLIMIT_AS, malloc fails in the driver, which then segfaults or aborts
        why = f"the driver crashed on it, or it needed more than {MEMORY_LIMIT >> 30} GB"
        return _failed(file, f"{file}: {reason} ({why}) {last[0]}".strip())
    try:
        result = json.loads(done.stdout[:OUTPUT_LIMIT])
    except ValueError:
        return _failed(file, f"{file}: the grader's process wrote no result")
    images: dict[str, dict[str, np.ndarray]] = {}
    if folder is not None:
        for path in sorted(folder.glob("*.npy")):
            scene, who, _ = path.name.split(".")
            images.setdefault(scene, {})[who] = np.load(path, allow_pickle=False)
    return Graded(result, images)
