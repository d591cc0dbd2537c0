"""Live reload: notice that the scene file changed and load it again, keeping the last good one.

Polling, not inotify: it needs no extra dependency, works the same on every platform and
filesystem, and 4 checks a second of one small file cost nothing. A change is a different
content hash; the stat (mtime, size) only decides whether to read the file, except while
its mtime is within a couple of seconds of now, where a coarse-mtime filesystem could hide a
second edit with the same size (the "racy" case, as git calls it), so it is hashed anyway.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from eggscene.config.loader import load_scene
from eggscene.errors import Problem, SceneError
from eggscene.scene import Scene

POLL_SECONDS = 0.25
RACY_SECONDS = 2.0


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
        self._stat = self._read_stat()
        self._digest = self._read_digest()

    def _read_stat(self) -> tuple[int, int] | None:
        try:
            st = self.path.stat()
        except OSError:
            return None
        return st.st_mtime_ns, st.st_size

    def _read_digest(self) -> bytes | None:
        try:
            return hashlib.sha256(self.path.read_bytes()).digest()
        except OSError:
            return None

    def changed(self) -> bool:
        """True once for each change of the file's content (appearing or vanishing included)."""
        now = self.clock()
        if now < self._next:
            return False
        self._next = now + self.interval
        stat = self._read_stat()
        racy = stat is not None and time.time() - stat[0] / 1e9 < RACY_SECONDS
        if stat == self._stat and not racy:
            return False
        self._stat = stat
        digest = self._read_digest()
        if digest == self._digest:
            return False
        self._digest = digest
        return True


@dataclass(frozen=True)
class Reloaded:
    """The file loaded: draw `scene` from now on."""

    scene: Scene


@dataclass(frozen=True)
class Failed:
    """The file did not load: keep drawing the last good scene, show `problems`."""

    problems: tuple[Problem, ...]

    def __str__(self) -> str:
        return "\n".join(str(p) for p in self.problems)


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
    ) -> None:
        self.path = Path(path)
        self.overrides = list(overrides)
        self.scene = self._previous = scene
        self.problems: tuple[Problem, ...] = ()
        self.watcher = watcher or FileWatcher(self.path)
        self._loader = loader

    def poll(self) -> Reloaded | Failed | None:
        """Reload if the file changed; None when it did not."""
        if not self.watcher.changed():
            return None
        try:
            scene = self._loader(self.path, self.overrides)
        except SceneError as error:
            self.problems = error.problems
            return Failed(error.problems)
        except Exception as error:  # a loader bug must not end the app; report it as such
            message = f"could not load ({type(error).__name__}: {error}); this is a bug"
            self.problems = (Problem(str(self.path), None, None, "", message),)
            return Failed(self.problems)
        self._previous, self.scene = self.scene, scene
        self.problems = ()
        return Reloaded(scene)

    def reject(self, message: str) -> Failed:
        """The scene just reloaded could not be drawn (a shader failed, say): go back to the
        one before it and report `message` as the file's problem."""
        self.scene = self._previous
        self.problems = (Problem(str(self.path), None, None, "", message),)
        return Failed(self.problems)
