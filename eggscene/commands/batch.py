"""`eggscene render A.yaml B.yaml ... -o DIR/`: each scene into `DIR/<stem>.png` (or `.gif`
with --frames), in `--jobs` processes started with the spawn method, so that each has an EGL
context of its own (a forked child would share the parent's). By default (`auto_workers`)
only a batch large enough to repay starting the workers gets them: llvmpipe already
rasterises with every core in one process, and a worker's start (Python, numpy, pyglet, an
EGL context) costs about as much as drawing several small scenes. Each worker then
rasterises with one thread (`LP_NUM_THREADS`), so that the workers share the cores instead of
fighting for them. A scene's problems, printed
with their places, do not stop the others; each job's output is printed whole, in the
scenes' order."""

from __future__ import annotations

import contextlib
import io
import multiprocessing
import os
import signal
import sys
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import resource_tracker

from eggscene.commands.common import inputs, load_or_report, one_line, shown
from eggscene.commands.draw import PROG, render_scene
from eggscene.files import Unwritable, check_output, same_file
from eggscene.scene.window import Window

WORKER_WORK = 40_000_000
"""Pixels (width x height x frames) a batch needs per worker for the workers to pay for
their start, set high on purpose: on 2 cores of llvmpipe (`python -m tools.bench --only
batch`, README) 2 workers were slower than one process for 16 stills of 200 x 200 (0.6 M
pixels) and for 4 animations of 400 x 400 x 8 frames (5 M), and no faster, within the shared
machine's noise, at 30 M; a batch that is not clearly large stays in one process."""


@dataclass(frozen=True)
class Job:
    """One scene of a batch and what `render_scene` needs to draw it."""

    scene: str
    output: str
    overrides: tuple[str, ...]
    size: tuple[int, int] | None
    start: float
    frames: int | None
    fps: float
    outputs: tuple[str, ...] = ()  # the whole batch's: none may be a file this scene reads


@dataclass(frozen=True)
class Done:
    status: int
    out: str  # what the job printed on stdout
    err: str  # and on stderr


def output_path(directory: str, scene: str, frames: int | None) -> str:
    stem = os.path.splitext(os.path.basename(scene))[0]
    return os.path.join(directory, f"{stem}{'.png' if frames is None else '.gif'}")


def run_job(job: Job) -> Done:
    """Load and draw one scene (in a worker process), its output captured."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            scene = load_or_report(job.scene, list(job.overrides))
            status = 1
            if scene is not None:
                read = inputs(scene, job.scene)
                status = 2 if _refused(job, read) else render_scene(
                    scene, job.output, job.size, job.start, job.frames, job.fps,
                    progress=False, inputs=read)  # fmt: skip
        except Exception as error:  # a bug, not a scene error: say it, go on with the rest
            print(f"{PROG}: {job.scene}: {one_line(error)}", file=sys.stderr)
            status = 1
        except SystemExit as stop:
            if not _in_worker:
                raise
            # The parent's SIGTERM (`_exit_now`), the write in progress cleaned up by now: the
            # pool's worker loop would catch it as the job's error and take the next job.
            os._exit(stop.code if isinstance(stop.code, int) else 1)
    return Done(status, out.getvalue(), err.getvalue())


def _refused(job: Job, read: list[str]) -> bool:
    """Whether `job` must not be drawn (said on stderr): its output is one of the files its
    scene reads (`read`: the scene file, meshes, lighting function; the one rule,
    `files.check_output`), or one of those files is where another scene of the batch
    writes."""
    try:
        check_output(job.output, read)
    except Unwritable as error:
        print(f"{PROG}: {error.message}", file=sys.stderr)
        return True
    for source in read:
        for output in job.outputs:
            if output != job.output and same_file(source, output):
                print(f"{PROG}: {shown(source)}, which {shown(job.scene)} reads, is where the "
                      f"batch writes {shown(output)}; write the batch elsewhere",
                      file=sys.stderr)  # fmt: skip
                return True
    return False


def auto_workers(jobs: list[Job], cpus: int | None = None) -> int:
    """The processes that draw `jobs` fastest, by the pixels they draw: one per WORKER_WORK,
    at most one per core and per job; 1 (this process) for a batch smaller than that. A job
    without --size is counted at the default window size (its file is not read here)."""
    cpus = cpus or os.cpu_count() or 1
    work = sum(_pixels(job) for job in jobs)
    return max(1, min(cpus, len(jobs), work // WORKER_WORK))


def _pixels(job: Job) -> int:
    width, height = job.size or Window().size
    return width * height * (job.frames or 1)


_in_worker = False  # set in the pool's workers: SIGTERM ends them (`run_job`)


def _worker_start() -> None:
    """In each worker, before its first context: one llvmpipe thread (the workers are the
    parallelism), then the signals (`_worker_signals`)."""
    global _in_worker
    _in_worker = True
    os.environ["LP_NUM_THREADS"] = "1"
    _worker_signals()


def _worker_signals() -> None:
    """In each worker: Ctrl+C is the parent's to handle (the terminal sends it to the whole
    process group, and a worker's KeyboardInterrupt would print a traceback); the parent's
    SIGTERM ends the worker through SystemExit, so that a write in progress removes its
    temporary file (`files.write_atomically`) instead of leaving it. The worker was born with
    SIGINT blocked (`_held_sigint`): ignored now, a Ctrl+C pending since its bootstrap is
    dropped as it is unblocked."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_now)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextlib.contextmanager
def _held_sigint() -> Iterator[None]:
    """SIGINT blocked, not ignored, while the pool spawns its workers: they inherit the mask
    (as multiprocessing's resource tracker is started), so that a Ctrl+C cannot reach one in
    its bootstrap, before `_worker_signals`, and print its traceback; and this process keeps
    it, to raise KeyboardInterrupt as the block ends (ignored, it was lost: the batch went on
    to its end). A Ctrl+C that gets through meanwhile is kept by a handler the same way."""
    if not hasattr(signal, "pthread_sigmask"):  # not POSIX: no such window to close
        yield
        return
    # Started first: starting it unblocks SIGINT when done, which would end the block early.
    resource_tracker.ensure_running()
    interrupted = []
    handler = signal.signal(signal.SIGINT, lambda signum, frame: interrupted.append(signum))
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)  # a pending one is kept now
        signal.signal(signal.SIGINT, handler)
    if interrupted:
        raise KeyboardInterrupt


def _exit_now(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)


def run_batch(jobs: list[Job], workers: int | None) -> int:
    """Draw every job with `workers` processes (1: in this one; None: `auto_workers`); 0, or
    1 if any failed.

    Ctrl+C stops at once: no job is started after it, the workers are ended (what they were
    writing is removed, never left half-written) and nothing more is printed; then
    KeyboardInterrupt goes on to the command line (status 130)."""
    if workers is None:
        workers = auto_workers(jobs)
    if workers <= 1 or len(jobs) == 1:
        results = map(run_job, jobs)
        return _report(results, len(jobs), PROG)
    pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=_context(),
                               initializer=_worker_start)  # fmt: skip
    try:
        # Submitting spawns the workers (a new interpreter each); the executor's manager
        # thread, started there too, keeps the blocked mask. Not `pool.map`: its results
        # cancel the jobs not started when Ctrl+C stops the loop, and a cancelled job that the
        # ended workers then break is a traceback from the manager thread (InvalidStateError).
        with _held_sigint():
            futures = [pool.submit(run_job, job) for job in jobs]
        status = _report((f.result() for f in futures), len(jobs), PROG)
    except KeyboardInterrupt:  # from the first moment: while spawning, waiting or printing
        _stop(pool)
        raise
    pool.shutdown()
    return status


def _context() -> multiprocessing.context.BaseContext:
    """The workers' start method: spawn, so that each makes an EGL context of its own."""
    return multiprocessing.get_context("spawn")


def _stop(pool: ProcessPoolExecutor) -> None:
    """End the workers now (SIGTERM: see `_worker_signals`; SIGKILL for one that does not
    end) and start no more jobs: the pool, its workers gone, fails the jobs left."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # the executor's
    for process in processes:
        with contextlib.suppress(OSError, ValueError):
            process.terminate()
    pool.shutdown(wait=False)
    for process in processes:
        process.join(timeout=5)
        if process.is_alive():
            with contextlib.suppress(OSError, ValueError):
                process.kill()
            process.join(timeout=5)


def _report(results: object, total: int, prog: str) -> int:
    failed = 0
    for done in results:
        sys.stdout.write(done.out)
        sys.stderr.write(done.err)
        failed += done.status != 0
    if failed:
        print(f"{prog}: {failed} of {total} scenes failed", file=sys.stderr)
    return 1 if failed else 0
