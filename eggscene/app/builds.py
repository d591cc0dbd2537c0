"""The meshes a key's change needs (`+` / `-`: the resolutions, `X`: normals none), built off
the UI thread, as live reload builds a reloaded scene's (`reload.SceneReloader`): a heavy
mesh never stops the frames, and the window draws the last good scene meanwhile.

Bounded as a loaded scene is: the changed scene must fit the load's budget of vertices
(`config.budget.MAX_VERTICES`, `over_budget`) before anything is built, and a formula's work
was bounded when it loaded (`MAX_OPERATIONS`). One build at a time, in one thread; key presses
coalesce: a request submitted while another waits replaces it, and the one being built is
given up at its next shape (its result is never shown). No pyglet: the window submits
`Request`s and takes `Built` or `BuildFailed` in `poll()` on its own thread, where the
renderer only uploads.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.config.budget import BYTES_PER_VERTEX, MAX_VERTICES
from eggscene.scene import Scene, Shape

if TYPE_CHECKING:
    from eggscene.app.live import Live
    from eggscene.geometry.mesh import Mesh


def build_mesh(shape: Shape) -> Mesh:
    """The float32 mesh of `shape`, as the renderer would build it."""
    import numpy as np

    from eggscene import geometry

    return geometry.build(shape, np.float32)


def over_budget(scene: Scene, limit: int = MAX_VERTICES) -> str | None:
    """Why `scene`'s meshes are too many to build (the load's rule: the distinct shapes'
    vertices, at most `limit`), or None."""
    total = sum(shape.vertex_count() for shape in scene.shapes())
    if total <= limit:
        return None
    return (f"the meshes would have {total:,} vertices (about "
            f"{total * BYTES_PER_VERTEX / 1e6:,.0f} MB), over the budget of {limit:,}")  # fmt: skip


def describe(shapes: tuple[Shape, ...]) -> str:
    """'egg 2048, teapot 32 and 3 more' for a message."""
    names = []
    for shape in shapes:
        resolution = getattr(shape, "resolution", None)
        name = f"{shape.kind} {resolution}" if resolution is not None else shape.kind
        if name not in names:
            names.append(name)
    shown = ", ".join(names[:3])
    return shown + (f" and {len(names) - 3} more" if len(names) > 3 else "")


@dataclass(frozen=True, eq=False)
class Request:
    """Draw `scene` (`live` applied to `file_scene`, the reloader's scene it was made from)
    once the meshes of `shapes` (those the renderer does not have) are built. `reloading`:
    the file just reloaded, its other meshes (`carried`) built by the reload thread for
    the keys' changes as they were then."""

    live: Live
    file_scene: Scene
    scene: Scene
    shapes: tuple[Shape, ...]
    carried: Mapping[Shape, Mesh] = field(default_factory=dict)
    reloading: bool = False


@dataclass(frozen=True)
class Built:
    """`request`'s meshes, built: upload them and draw its scene."""

    request: Request
    meshes: Mapping[Shape, Mesh] = field(default_factory=dict)


@dataclass(frozen=True)
class BuildFailed:
    """`request`'s meshes could not be built: keep the scene drawn, say `message`."""

    request: Request
    message: str


@dataclass(frozen=True)
class Progress:
    """The build under way: `done` of its request's shapes built, for `seconds` so far."""

    request: Request
    done: int
    seconds: float

    def text(self) -> str:
        shapes = self.request.shapes
        return (f"building {describe(shapes)}: {self.done} of {len(shapes)} meshes, "
                f"{self.seconds:.1f} s; drawing the last scene meanwhile")  # fmt: skip


class BuildQueue:
    """Builds the meshes of the newest `Request` in a thread of its own.

    `build(shape)` makes one mesh (`build_mesh`); `clock` times the progress. With
    `background=False` nothing runs until `run_pending()` is called (the tests' way to step
    it without a thread).
    """

    def __init__(
        self,
        build: Callable[[Shape], Mesh] = build_mesh,
        clock: Callable[[], float] = time.monotonic,
        background: bool = True,
    ) -> None:
        self._build, self._clock = build, clock
        self._lock = threading.Condition()
        self._pending: Request | None = None  # the newest request, not started yet
        self._running: Request | None = None
        self._done = 0
        self._started = 0.0
        self._result: Built | BuildFailed | None = None
        self._stop = False
        self._thread: threading.Thread | None = None
        if background:
            self._thread = threading.Thread(target=self._work, name="mesh-builds", daemon=True)
            self._thread.start()

    def submit(self, request: Request) -> None:
        """Build `request` next, instead of any request still waiting or being built."""
        with self._lock:
            self._pending, self._result = request, None
            self._lock.notify()

    def cancel(self) -> None:
        """Build nothing more of what was submitted (the window drew a change at once)."""
        with self._lock:  # the shape being built is finished, and its request dropped
            self._pending, self._running, self._result = None, None, None
            self._lock.notify()

    @property
    def busy(self) -> bool:
        """Whether a request is waiting or being built."""
        with self._lock:
            return self._pending is not None or self._running is not None

    def progress(self) -> Progress | None:
        """What is being built now, or None."""
        with self._lock:
            request = self._running or self._pending
            if request is None:
                return None
            done = self._done if self._running is request else 0
            seconds = self._clock() - self._started if self._running is request else 0.0
            return Progress(request, done, seconds)

    def poll(self) -> Built | BuildFailed | None:
        """The newest request's result, once (None while it builds, or when there is none)."""
        with self._lock:
            result, self._result = self._result, None
            return result

    def close(self) -> None:
        """Stop the thread at its next shape; a mesh half built is not waited for long (the
        thread is a daemon: quitting does not wait for it)."""
        with self._lock:
            self._stop, self._pending = True, None
            self._lock.notify()
        if self._thread is not None:
            self._thread.join(timeout=0.2)

    def run_pending(self) -> None:
        """Build the waiting request here and now (background=False)."""
        with self._lock:
            request, self._pending = self._pending, None
            if request is None:
                return
            self._start(request)
        self._run(request)

    # -- the thread -----------------------------------------------------------------------

    def _work(self) -> None:
        while True:
            with self._lock:
                while self._pending is None and not self._stop:
                    self._lock.wait()
                if self._stop:
                    return
                request, self._pending = self._pending, None
                self._start(request)
            self._run(request)

    def _start(self, request: Request) -> None:
        self._running, self._done, self._started = request, 0, self._clock()

    def _run(self, request: Request) -> None:
        meshes: dict[Shape, Mesh] = {}
        outcome: Built | BuildFailed
        for shape in request.shapes:
            if self._superseded(request):
                return
            try:
                meshes[shape] = self._build(shape)
            except Exception as error:  # a mesh that cannot be built: said, the scene kept
                outcome = BuildFailed(request, f"cannot build {describe((shape,))}: "
                                               f"{type(error).__name__}: {error}")  # fmt: skip
                break
            with self._lock:
                self._done = len(meshes)
        else:
            outcome = Built(request, meshes)
        with self._lock:
            if self._running is request:
                self._running = None
                if self._pending is None and not self._stop:
                    self._result = outcome

    def _superseded(self, request: Request) -> bool:
        with self._lock:
            if self._stop or self._pending is not None or self._running is not request:
                if self._running is request:
                    self._running = None
                return True
            return False
