"""matplotlib as every plot of eggscene and its tools takes it (an optional dependency: the
callers say which extra to install when it is missing)."""

from __future__ import annotations

from typing import Any


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend: files only, no display needed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
