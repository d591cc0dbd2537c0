"""The limits a worker process for untrusted text runs under (a student's GLSL compiled in
`eggscene check`, graded in `eggscene grade`): address space and no core file, set in the
child before it execs. Imports nothing heavy, so that `check` stays without numpy and pyglet."""

from __future__ import annotations

import math
import resource  # here, not in the forked child: importing there, in a threaded parent, can hang
from collections.abc import Callable


def child_limits(memory: int, cpu_seconds: float | None = None) -> Callable[[], None]:
    """A `preexec_fn` for subprocess: at most `memory` bytes of address space, no core dump
    (a driver that crashes on a hostile shader must not leave GBs on disk), and with
    `cpu_seconds` at most that much CPU time: a backstop that ends the child even when its
    parent is gone before its timeout could (a window closed while a worker compiles)."""

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if cpu_seconds is not None:
            limit = math.ceil(cpu_seconds)
            resource.setrlimit(resource.RLIMIT_CPU, (limit, limit))

    return apply
