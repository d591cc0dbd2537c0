"""Work counted instead of timed: the lines of Python a call runs and the memory it peaks at
do not change with the machine's load, so a bound on them fails when the cost regresses and
never because the machine is busy (the times themselves are tools.bench's)."""

from __future__ import annotations

import importlib.util
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path


def _folder(package: str) -> str | None:
    """Where `package` is installed; None if it is not (nothing of it can run)."""
    spec = importlib.util.find_spec(package)
    return None if spec is None or spec.origin is None else str(Path(spec.origin).parent)


def lines_run(fn: Callable[[], object], packages: tuple[str, ...] = ("eggscene",)) -> int:
    """How many lines of `packages`' own code calling `fn` runs."""
    return lines_and_peak(fn, packages)[0]


def lines_and_peak(
    fn: Callable[[], object], packages: tuple[str, ...] = ("eggscene",), memory: bool = False
) -> tuple[int, int]:
    """(lines of `packages` run, peak bytes allocated, 0 unless `memory`) while `fn()` runs;
    `fn` catches what it expects (an exception out of it is a failure)."""
    folders = tuple(f for f in map(_folder, packages) if f is not None)
    count = 0

    def local(frame, event, arg):  # noqa: ANN001, ANN202 - sys.settrace's signature
        nonlocal count
        if event == "line":
            count += 1
        return local

    def calls(frame, event, arg):  # noqa: ANN001, ANN202
        return local if frame.f_code.co_filename.startswith(folders) else None

    before = sys.gettrace()
    if memory:
        tracemalloc.start()
    sys.settrace(calls)
    try:
        fn()
        peak = tracemalloc.get_traced_memory()[1] if memory else 0
    finally:
        sys.settrace(before)
        if memory:
            tracemalloc.stop()
    return count, peak
