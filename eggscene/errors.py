"""Problems found in a scene file, each with its place, and the exception that carries them."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class Problem:
    """One mistake: where (file, 1-based line and column, key path) and what (message, hint)."""

    file: str
    line: int | None
    column: int | None
    path: str
    message: str
    hint: str | None = None

    def as_warning(self) -> str:
        """`FILE:LINE:COL: KEY.PATH: warning: message (hint)`: an error's form with `warning:`
        before the message, so place and hint read the same."""
        return str(replace(self, message=f"warning: {self.message}"))

    def __str__(self) -> str:
        place = self.file
        if self.line is not None:
            place += f":{self.line}:{self.column or 1}"
        text = f"{place}: {self.path}: {self.message}" if self.path else f"{place}: {self.message}"
        return f"{text} ({self.hint})" if self.hint else text


MAX_SHOWN = 50  # problems printed of one load; a file with thousands is one mistake repeated


def report(problems: Sequence[Problem], limit: int = MAX_SHOWN) -> str:
    """The first `limit` of `problems`, one a line, and how many more there are."""
    lines = [str(p) for p in problems[:limit]]
    if len(problems) > limit:
        more = len(problems) - limit
        lines.append(f"... and {more:,} more problem{'s' if more > 1 else ''} "
                     f"({len(problems):,} in all)")  # fmt: skip
    return "\n".join(lines)


def listing(names: Iterable[str], limit: int = 10) -> str:
    """`a, b, c`: at most `limit` of `names`, then `and N more`, so that a hint stays a line."""
    names = list(names)
    shown = ", ".join(names[:limit])
    return f"{shown} and {len(names) - limit:,} more" if len(names) > limit else shown


class SceneError(Exception):
    """A scene that could not be loaded; `problems` lists every mistake found in one pass
    (its str, the first MAX_SHOWN of them and a count)."""

    def __init__(self, problems: Iterable[Problem]) -> None:
        self.problems: tuple[Problem, ...] = tuple(problems)
        super().__init__(report(self.problems))

    def __str__(self) -> str:
        return report(self.problems)


class BuildError(ValueError):
    """A shape whose mesh cannot be built although its scene loaded: a surface with no area,
    a mesh file changed since. `hint` says what to do, or is None (its str has both). Here,
    in the lowest layer, so that the command line can name it without importing numpy."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message if hint is None else f"{message} ({hint})")
        self.message, self.hint = message, hint
