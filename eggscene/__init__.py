"""eggscene: config-driven Phong lighting scenes on pyglet, on screen and headless.

Importing the package imports no GL: `load_scene` and the geometry work on machines
without one. `render` and `render_frames` import the renderer (and pyglet) on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from eggscene.config.loader import load_scene, load_scene_text
from eggscene.errors import SceneError

if TYPE_CHECKING:
    from collections.abc import Iterable, Iterator

    import numpy as np

    from eggscene.scene import Scene
    from eggscene.web.notebook import Shown

__all__ = ["SceneError", "load_scene", "load_scene_text", "render", "render_frames", "show"]
__version__ = "0.1.0"


def render(scene: Scene, size: tuple[int, int] | None = None, time: float = 0.0) -> np.ndarray:
    """Draw `scene` offscreen; (H, W, 3) uint8, top row first. See `eggscene.gl.headless`."""
    from eggscene.gl.headless import render as _render

    return _render(scene, size=size, time=time)


def render_frames(
    scene: Scene, times: Iterable[float], size: tuple[int, int] | None = None
) -> Iterator[np.ndarray]:
    """Draw `scene` offscreen at each of `times` (seconds: spins and moving lights); an
    iterator of (H, W, 3) uint8 frames, top row first, each drawn when it is asked for and
    equal to `render(scene, size, t)`. For an animation at F frames per second starting at
    T, pass `[T + k / F for k in range(N)]`.

    >>> frames = list(eggscene.render_frames(scene, [k / 24 for k in range(48)], (320, 320)))
    """
    from eggscene.gl.headless import render_frames as _render_frames

    return _render_frames(scene, times, size=size)


def show(scene_or_path: Scene | str, *overrides: str) -> Shown:
    """The scene for a Jupyter notebook: shown there as the interactive web page, and as
    `render`'s picture where JavaScript does not run. See `eggscene.web.notebook.show`."""
    from eggscene.web.notebook import show as _show

    return _show(scene_or_path, *overrides)
