"""The limits a worker for untrusted text runs under (`eggscene.limits`), and the compile
worker's answer (`eggscene.gl.compile_check`) when something it did not expect happens."""

from __future__ import annotations

import io
import json
import signal
import subprocess
import sys

from eggscene.gl import compile_check
from eggscene.limits import child_limits


def test_a_cpu_limit_ends_a_child_that_spins_whatever_its_parent_does():
    """The backstop for a worker whose parent is gone: its own CPU limit ends it (counted in
    CPU seconds, so a loaded machine makes it slower, never wrong)."""
    spin = [sys.executable, "-c", "while True: pass"]
    done = subprocess.run(spin, preexec_fn=child_limits(4 << 30, cpu_seconds=1), timeout=120,
                          check=False)  # fmt: skip
    assert done.returncode in (-signal.SIGXCPU, -signal.SIGKILL)


def test_without_a_cpu_limit_only_memory_and_core_are_limited():
    done = subprocess.run([sys.executable, "-c",
                           "import resource; print(resource.getrlimit(resource.RLIMIT_CPU)[0],"
                           " resource.getrlimit(resource.RLIMIT_CORE)[0])"],
                          preexec_fn=child_limits(4 << 30), capture_output=True, text=True,
                          timeout=120, check=False)  # fmt: skip
    assert done.stdout.split() == [str(-1), "0"]  # RLIM_INFINITY, no core dump


def test_an_unexpected_error_in_the_worker_is_a_failed_answer_with_its_reason(monkeypatch):
    def broken(request: dict) -> None:
        raise OSError("no such device")

    monkeypatch.setattr(compile_check, "_compile", broken)
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps({"path": "s.yaml"})))
    out = io.StringIO()
    monkeypatch.setattr(sys, "stdout", out)
    assert compile_check.main() == 0
    answer = json.loads(out.getvalue().strip().splitlines()[-1])
    assert answer == {"status": "failed", "message": "OSError: no such device"}


def test_the_answer_is_read_from_the_last_line_whatever_was_printed_before(monkeypatch):
    printed = b"a library's chatter\n" + json.dumps({"status": "ok", "message": ""}).encode()

    def run(*args: object, **kwargs: object) -> subprocess.CompletedProcess:
        return subprocess.CompletedProcess(args, 0, stdout=printed, stderr=b"")

    monkeypatch.setattr(subprocess, "run", run)
    assert compile_check.compile_function("s.yaml", []) == compile_check.Compiled("ok", "")
