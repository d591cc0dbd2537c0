"""The window: its size and background."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.options import RGB


@dataclass(frozen=True)
class Window:
    size: tuple[int, int] = (800, 800)
    background: RGB = (0.0, 0.0, 0.0)
