"""A progress bar on stderr, drawn only on a terminal: a log or a pipe gets no such noise."""

from __future__ import annotations

import sys
import time
from typing import TextIO

WIDTH = 30  # characters of the bar between its brackets


class Bar:
    """`label [#####.....] k/n what`, redrawn in place as steps complete, cleared at the end.

    Nothing at all unless `stream` (stderr) is a terminal, or when `quiet`."""

    def __init__(self, label: str, total: int, stream: TextIO | None = None,
                 quiet: bool = False) -> None:  # fmt: skip
        self.label, self.total = label, max(total, 1)
        self.stream = stream or sys.stderr
        self.shown = not quiet and bool(getattr(self.stream, "isatty", lambda: False)())
        self.count = 0
        self.start = time.perf_counter()

    def step(self, what: str = "") -> None:
        """Show that the next step, `what`, is starting (the bar counts the ones done)."""
        self._draw(what)
        self.count += 1

    def _draw(self, what: str) -> None:
        if not self.shown:
            return
        filled = WIDTH * min(self.count, self.total) // self.total
        bar = "#" * filled + "." * (WIDTH - filled)
        text = f"{self.label} [{bar}] {self.count}/{self.total} {what}".rstrip()
        self.stream.write("\r\x1b[K" + text)
        self.stream.flush()

    def done(self) -> float:
        """Clear the bar; the seconds since it started."""
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
        return time.perf_counter() - self.start
