"""Live reload: notice that the scene file changed and load it again, keeping the last good one.

Polling, not inotify: it needs no extra dependency, works the same on every platform and
filesystem, and 4 checks a second of one small file cost nothing. A change is a different
content hash, and the content is hashed at every check: a same-size rewrite whose mtime was
put back (cp -p, rsync -t, tar) leaves the stat as it was. The read is the loader's: a regular
file only, opened without blocking (a FIFO swapped in is not waited on) and never past the
loader's limit (a symlink to /dev/zero or a 5 GB file costs no more than 1 MB). The mesh
files the last good scene reads (`shape: mesh`) are watched too, by their stat: size, mtime,
ctime and inode (ctime cannot be put back, and a mesh may be 64 MB, too much to hash 4
times a second).

In the window, `SceneReloader(background=True)` watches, loads and builds the new scene's
meshes (`prepare`) in a thread of its own, so that neither a huge file nor a costly formula
stops the frame loop: the window keeps drawing the last good scene meanwhile (a formula's
work is bounded at load, `MAX_OPERATIONS`). The UI thread takes the results in `poll()`, and
only uploads; the last good scene is only ever changed there.
"""

from __future__ import annotations

import hashlib
import queue
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from eggscene.config.loader import load_scene, read_scene_bytes
from eggscene.errors import Problem, SceneError, report
from eggscene.scene import Scene, Shape

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh

POLL_SECONDS = 0.25


class FileWatcher:
    """Says when the content of `path` changed, checking at most every `interval` seconds."""

    def __init__(
        self,
        path: str | Path,
        interval: float = POLL_SECONDS,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.path = Path(path)
        self.interval = interval
        self.clock = clock
        self._next = clock() + interval
        self.also: tuple[Path, ...] = ()  # the scene's mesh files
        self._digest = self._read_digest()
        self._also_digest = self._stat_digest()

    def watch_also(self, paths: Sequence[str | Path]) -> None:
        """Watch these files too (a scene's meshes), as they are now; the scene file's own
        last content is kept, so that an edit saved meanwhile is still a change."""
        self.also = tuple(Path(p) for p in paths)
        self._also_digest = self._stat_digest()

    def _stat_digest(self) -> bytes:
        h = hashlib.sha256()
        for path in self.also:
            try:
                s = path.stat()
                h.update(repr((s.st_size, s.st_mtime_ns, s.st_ctime_ns, s.st_ino)).encode())
            except OSError as error:
                h.update(repr(error.errno).encode())
        return h.digest()

    def _read_digest(self) -> bytes | None:
        """The hash of what loading the file would read: its bytes (bounded), or what the
        loader says of it (missing, a FIFO, too large...), so that each change of either is
        one change."""
        try:
            return hashlib.sha256(read_scene_bytes(self.path)).digest()
        except SceneError as error:
            return hashlib.sha256(str(error).encode("utf-8", "backslashreplace")).digest()

    def changed(self) -> bool:
        """True once for each change of the file's content (appearing or vanishing included)."""
        now = self.clock()
        if now < self._next:
            return False
        self._next = now + self.interval
        digest, also = self._read_digest(), self._stat_digest()
        if (digest, also) == (self._digest, self._also_digest):
            return False
        self._digest, self._also_digest = digest, also
        return True


def mesh_files(scene: Scene) -> list[str]:
    """The files the scene reads besides its own (`Scene.files`: meshes, the student's
    lighting function), which are watched with it."""
    return scene.files()


class Refused(Exception):
    """Raised by a reloader's `prepare`: the scene is not to be drawn, for the reason given
    (the file's problem, shown as it is)."""


@dataclass(frozen=True)
class Reloaded:
    """The file loaded: draw `scene` from now on; `meshes`, built in the thread by `prepare`,
    are those of its shapes the UI thread need not build (`Renderer.set_scene`)."""

    scene: Scene
    meshes: Mapping[Shape, Mesh] = field(default_factory=dict)


@dataclass(frozen=True)
class Failed:
    """The file did not load: keep drawing the last good scene, show `problems`."""

    problems: tuple[Problem, ...]

    def __str__(self) -> str:
        return report(self.problems)


class SceneReloader:
    """The scene at `path` (with `overrides`), reloaded when the file changes.

    `scene` is always the last scene that loaded; `problems` are those of the last failed
    load, empty once the file loads again.
    """

    def __init__(
        self,
        path: str | Path,
        scene: Scene,
        overrides: Sequence[str] = (),
        watcher: FileWatcher | None = None,
        loader: Callable[[Path, Sequence[str]], Scene] = load_scene,
        background: bool = False,
        prepare: Callable[[Scene], Mapping[Shape, Mesh]] | None = None,
    ) -> None:
        self.path = Path(path)
        self.overrides = list(overrides)
        self.scene = self._previous = scene
        self.problems: tuple[Problem, ...] = ()
        self.watcher = watcher or FileWatcher(self.path)
        self.watcher.watch_also(mesh_files(scene))
        self._loader = loader
        self.background = background
        self._prepare = prepare
        self._results: queue.SimpleQueue = queue.SimpleQueue()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def poll(self) -> Reloaded | Failed | None:
        """Reload if the file changed; None when it did not. With `background`, the newest
        result the thread has finished since the last poll (never waiting for one)."""
        if not self.background:
            return self._take(self._check())
        if self._thread is None:
            self._thread = threading.Thread(target=self._watch, name="scene-reload",
                                            daemon=True)  # fmt: skip
            self._thread.start()
        outcome = None
        while True:
            try:
                outcome = self._results.get_nowait()
            except queue.Empty:
                break
        return self._take(outcome)

    def close(self) -> None:
        """Stop the background thread (if any) and wait for it."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)

    def _watch(self) -> None:
        while not self._stop.wait(self.watcher.interval / 4):
            outcome = self._check()
            if outcome is not None:
                self._results.put(outcome)

    def _check(self) -> Reloaded | tuple[Problem, ...] | None:
        """A loaded scene (its meshes prepared), the problems of a failed load, or None when
        the file is as it was. Touches no state but the watcher's: it may run in the thread."""
        if not self.watcher.changed():
            return None
        try:
            scene = self._loader(self.path, self.overrides)
            self.watcher.watch_also(mesh_files(scene))
        except SceneError as error:
            return error.problems
        except Exception as error:  # a loader bug must not end the app; report it as such
            message = f"could not load ({type(error).__name__}: {error}); this is a bug"
            return (Problem(str(self.path), None, None, "", message),)
        if self._prepare is None:
            return Reloaded(scene)
        try:
            return Reloaded(scene, self._prepare(scene))
        except Refused as error:  # `prepare` says why itself (a function that cannot compile)
            return (Problem(str(self.path), None, None, "", str(error)),)
        except Exception as error:  # a mesh that cannot be built: the file's problem
            return (Problem(str(self.path), None, None, "", f"cannot build its meshes: "
                            f"{type(error).__name__}: {error}"),)  # fmt: skip

    def _take(self, outcome: Reloaded | tuple[Problem, ...] | None) -> Reloaded | Failed | None:
        if outcome is None:
            return None
        if isinstance(outcome, tuple):
            self.problems = outcome
            return Failed(outcome)
        self._previous, self.scene = self.scene, outcome.scene
        self.problems = ()
        return outcome

    def reject(self, message: str) -> Failed:
        """The scene just reloaded could not be drawn (a shader failed, say): go back to the
        one before it and report `message` as the file's problem."""
        self.scene = self._previous
        self.problems = (Problem(str(self.path), None, None, "", message),)
        return Failed(self.problems)


def build_meshes(scene: Scene) -> dict[Shape, Mesh]:
    """The float32 meshes of `scene`'s shapes, as the renderer would build them (`prepare`
    for the window's reloader: built in its thread, uploaded by the UI thread)."""
    from eggscene.app.builds import build_mesh  # the keys' builds make theirs the same way

    return {shape: build_mesh(shape) for shape in scene.shapes()}
