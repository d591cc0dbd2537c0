"""eggscene: config-driven Phong lighting scenes on pyglet, on screen and headless.

Importing the package imports no GL: `load_scene` and the geometry work on machines
without one. `render` imports the renderer (and pyglet) on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from eggscene.config.loader import load_scene, load_scene_text
from eggscene.errors import SceneError

if TYPE_CHECKING:
    import numpy as np

    from eggscene.scene import Scene

__all__ = ["SceneError", "load_scene", "load_scene_text", "render"]
__version__ = "0.1.0"


def render(scene: Scene, size: tuple[int, int] | None = None, time: float = 0.0) -> np.ndarray:
    """Draw `scene` offscreen; (H, W, 3) uint8, top row first. See `eggscene.gl.headless`."""
    from eggscene.gl.headless import render as _render

    return _render(scene, size=size, time=time)
