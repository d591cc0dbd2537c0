"""`eggscene.show(scene_or_path, *overrides)`: the scene in a Jupyter notebook.

Jupyter shows the returned object as the interactive page (`_repr_html_`: the exported page
in an iframe's `srcdoc`, so it needs no server and no file beside the notebook), and front
ends without JavaScript (nbconvert to PDF, GitHub's notebook view) as its picture
(`_repr_png_`: `eggscene.render`'s, drawn headless when first asked for).
"""

from __future__ import annotations

import html
import io
from pathlib import Path

from eggscene.scene import Scene
from eggscene.web import adapter
from eggscene.web.page import page_html


class Shown:
    """A scene as a notebook displays it.

    Attributes
    ----------
    scene : the validated scene
    """

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self._png: bytes | None = None

    def html(self) -> str:
        """The page itself (what `eggscene export -o page.html` writes)."""
        return page_html(self.scene)

    def _repr_html_(self) -> str:
        width, height = self.scene.window.size
        # The iframe is sized in CSS pixels; the page draws at device pixels inside it, so on
        # a screen of device pixel ratio 2 an 800x800 scene takes 400x400 CSS pixels there.
        return (f'<iframe srcdoc="{html.escape(self.html(), quote=True)}" width="{width}" '
                f'height="{height}" style="border: 0; max-width: 100%;" '
                f'title="{html.escape(self.scene.title)}"></iframe>')  # fmt: skip

    def _repr_png_(self) -> bytes:
        if self._png is None:
            from PIL import Image

            from eggscene.gl import headless

            out = io.BytesIO()
            Image.fromarray(headless.render(self.scene)).save(out, format="PNG")
            self._png = out.getvalue()
        return self._png


def show(scene_or_path: Scene | str | Path, *overrides: str) -> Shown:
    """The scene (a `Scene`, or a scene file's path) with `--set` overrides, for Jupyter.

    A `Scene` with overrides is loaded again from its file (`scene.source`), so that the
    overrides are validated as the command line's are; a `Scene` made in Python has no
    file, and then takes none (ValueError). A broken file raises `SceneError`, located.

    >>> eggscene.show("scenes/two_lights.yaml", "lights.blue.orbit.azimuth=90")  # doctest: +SKIP
    """
    if isinstance(scene_or_path, Scene):
        if not overrides:
            return Shown(scene_or_path)
        if scene_or_path.source is None:
            raise ValueError("a Scene made in Python has no file to apply overrides to; "
                             "use dataclasses.replace, or pass the scene file's path")
        scene_or_path = scene_or_path.source
    return Shown(adapter.load(scene_or_path, overrides))
