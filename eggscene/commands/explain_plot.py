"""`eggscene explain --plot OUT.png`: the exercise's Fig. 2 on the GPU image.

At each explained pixel the vectors of the formula, projected by the scene's camera: N (white),
V (grey), and per light its vector terms (`cpu.formula.TERMS`: L solid, R or H dashed) in the
light's colour. Arrows are a fixed
fraction of the point's distance to the eye long, so that they read the same at any zoom.
matplotlib (Agg) is imported only here.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

import numpy as np

from eggscene.cpu.formula import TERMS
from eggscene.files import write_atomically
from eggscene.plotting import pyplot

ARROW = 0.18  # world length of an arrow, per unit of distance from the eye to the point


def _project(scene, size: tuple[int, int], points: np.ndarray) -> np.ndarray:
    """(N, 3) world -> (N, 2) image pixels, top-left origin (pixel centres at +0.5)."""
    width, height = size
    view = scene.camera.view_matrix()
    proj = scene.camera.projection_matrix(width / height)
    clip = np.column_stack([points, np.ones(len(points))]) @ (proj @ view).T
    ndc = clip[:, :2] / clip[:, 3:4]
    return np.column_stack([(ndc[:, 0] + 1) * width / 2, (1 - ndc[:, 1]) * height / 2])


def _light_colour(light) -> tuple[float, float, float]:
    c = np.asarray(light.diffuse, dtype=np.float64)
    c = c / c.max() if c.max() > 0 else np.array([1.0, 1.0, 1.0])
    return tuple(float(0.6 * v + 0.4) for v in c)  # lightened: blue on black is unreadable


PLOT_HINT = "pip install 'eggscene[plot]' (or: pip install matplotlib)"


def plot_available(prog: str) -> bool:
    """Whether matplotlib can be imported; if not, one line on stderr naming the extra."""
    import importlib.util

    if importlib.util.find_spec("matplotlib") is not None:
        return True
    print(f"{prog}: --plot needs matplotlib, which is not installed: {PLOT_HINT}",
          file=sys.stderr)  # fmt: skip
    return False


def plot(image: np.ndarray, scene, explanations: Sequence, path: str,
         inputs: Sequence[str] = ()) -> None:  # fmt: skip
    """Write `image` ((H, W, 3) uint8) with each explanation's arrows to `path` (atomically,
    never over one of `inputs`)."""
    plt = pyplot()
    height, width = image.shape[:2]
    dpi = 100
    scale = max(1.0, 640 / max(width, height))  # small renders are enlarged for legibility
    fig = plt.figure(figsize=(width * scale / dpi, height * scale / dpi), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.imshow(image, interpolation="nearest", extent=(0, width, height, 0))
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.axis("off")
    eye = np.asarray(scene.camera.eye, dtype=np.float64)
    model = scene.lighting.model
    for e in explanations:
        s = e.sample
        x, y = e.pixel
        ax.plot([x + 0.5], [y + 0.5], "o", ms=4, mfc="none", mec="red")
        if s is None:
            continue
        length = ARROW * float(np.linalg.norm(eye - s.point))
        arrows = [("N", s.normal, (1.0, 1.0, 1.0), "-"), ("V", s.view, (0.6, 0.6, 0.6), "-")]
        for part in s.lights:
            colour = _light_colour(part.light)
            vectors = [t for t in TERMS if t.kind == "vector" and t.applies(part.light)]
            for i, t in enumerate(vectors):
                arrows.append((f"{t.symbol_for(model)} {part.light.name}",
                               getattr(part, t.name), colour, "-" if i == 0 else "--"))  # fmt: skip
        for label, vector, colour, style in arrows:
            start, end = _project(scene, (width, height),
                                  np.array([s.point, s.point + length * vector]))  # fmt: skip
            ax.annotate("", xy=end, xytext=start, arrowprops={
                "arrowstyle": "-|>", "color": colour, "lw": 1.6, "linestyle": style,
                "shrinkA": 0, "shrinkB": 0})  # fmt: skip
            ax.text(end[0], end[1], f" {label}", color=colour, fontsize=9, va="center",
                    bbox={"facecolor": "black", "alpha": 0.4, "pad": 1, "lw": 0})  # fmt: skip
    kind = os.path.splitext(path)[1].lower().lstrip(".")
    kind = {"jpg": "jpeg", "tif": "tiff"}.get(kind, kind)
    try:
        write_atomically(path, lambda f: fig.savefig(f, dpi=dpi, format=kind), inputs)
    finally:
        plt.close(fig)
