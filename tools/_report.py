"""What every tool prints: plain-text tables, JSON, optional matplotlib plots, progress.

Kept apart from the numerics so that each tool is: parse arguments, call the library, hand
the rows to these helpers, set the exit code.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import time
from pathlib import Path
from typing import Any, TextIO

from eggscene.commands.common import strict_json
from eggscene.commands.table import fmt, table  # noqa: F401  (every tool prints with them)
from eggscene.plotting import pyplot  # noqa: F401  (the tools' plots: _report.pyplot)

PLOT_HINT = "pip install matplotlib (an eggscene dependency: reinstall it)"


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """--json [FILE], --plot FILE.png and --quiet, the same for every tool."""
    parser.add_argument(
        "--json",
        metavar="FILE",
        nargs="?",
        const="-",
        default=None,
        help="write the results as JSON to FILE ('-' or no FILE: stdout, instead of the table)",
    )
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help=f"draw the results with matplotlib into FILE.png (needs matplotlib: {PLOT_HINT})",
    )
    parser.add_argument(
        "--quiet",
        action="store_true",
        help="no progress on stderr",
    )


def have_matplotlib() -> bool:
    """Whether matplotlib can be imported (the optional `plot` extra)."""
    return importlib.util.find_spec("matplotlib") is not None


def check_plot_available(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    """Fail early, with the fix, when --plot is asked for without matplotlib."""
    if args.plot is not None and not have_matplotlib():
        parser.error(f"--plot needs matplotlib, which is not installed: {PLOT_HINT}")


def save_figure(fig: Any, path: str, top: float = 1.0) -> None:
    """Lay out, write and close a matplotlib figure (every tool's plots look alike).

    `top` (a fraction of the figure's height) keeps the axes below it, leaving room above
    for a legend of the whole figure (which the layout does not see)."""
    fig.tight_layout(rect=(0, 0, 1, top))
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def write_json(data: object, destination: str) -> None:
    """`data` as indented JSON to `destination` ('-' is stdout); NaN and inf become null."""
    text = json.dumps(strict_json(data), indent=2, allow_nan=False)
    if destination == "-":
        sys.stdout.write(text + "\n")
    else:
        Path(destination).write_text(text + "\n")




class Progress:
    """'tool: step i/n: what' on stderr: rewritten in place on a terminal, every few seconds
    otherwise (so that a CI log shows a long run is alive), nothing when `quiet`."""

    def __init__(
        self, name: str, total: int, quiet: bool = False, stream: TextIO | None = None
    ) -> None:
        self.name, self.total, self.quiet = name, max(total, 1), quiet
        self.stream = stream or sys.stderr
        self.count = 0
        self._tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._last = 0.0
        self._start = time.perf_counter()

    def step(self, what: str) -> None:
        """One more step done (or starting): `what` it is."""
        self.count += 1
        if self.quiet:
            return
        now = time.perf_counter()
        text = f"{self.name}: {self.count}/{self.total} {what}"
        if self._tty:
            self.stream.write("\r\x1b[K" + text)
            self.stream.flush()
        elif now - self._last >= 2.0 or self.count in (1, self.total):
            self.stream.write(text + "\n")
            self._last = now

    def done(self) -> None:
        """Finish the line with the elapsed time."""
        if self.quiet:
            return
        elapsed = time.perf_counter() - self._start
        end = "\r\x1b[K" if self._tty else ""
        self.stream.write(f"{end}{self.name}: done, {self.count} steps in {elapsed:.1f} s\n")
        self.stream.flush()
