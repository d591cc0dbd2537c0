"""The limits a worker process for untrusted text runs under (a student's GLSL compiled in
`eggscene check`, graded in `eggscene grade`): address space and no core file, set in the
child before it execs. Imports nothing heavy, so that `check` stays without numpy and pyglet."""

from __future__ import annotations

from collections.abc import Callable


def child_limits(memory: int) -> Callable[[], None]:
    """A `preexec_fn` for subprocess: at most `memory` bytes of address space, no core dump
    (a driver that crashes on a hostile shader must not leave GBs on disk)."""

    def apply() -> None:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    return apply
