"""The picked pixel's panel: `eggscene explain`'s text for one point, compacted to a few
lines per light, as plain strings (laid out without GL; the window puts them in labels).

The numbers are formatted by the same functions as the command's text (`commands.explain`'s
`number` and `vector`), from the same `cpu.explain.PixelExplanation`, so the two agree.
"""

from __future__ import annotations

import numpy as np

from eggscene.commands.explain import number, vector
from eggscene.cpu.explain import PixelExplanation
from eggscene.scene import Scene

HINT = "Esc or a click on the background clears"


def panel_lines(e: PixelExplanation, scene: Scene) -> list[str]:
    """The panel for `e` (a surface point; the background has no panel): where, N and V,
    per light L, d, att, N.L, R.V (or N.H) and its power, the three terms, then the sum."""
    sample, m = e.sample, e.material
    if sample is None or m is None:
        return []
    lighting = scene.lighting
    x, y = e.pixel
    side = "front" if e.front else "back face (-N, back material)"
    lines = [
        f"{e.object} at pixel {x},{y}, {side}; shading {lighting.shading}, "
        f"model {lighting.model}, viewer {lighting.viewer}",
        f"P = {vector(sample.point)}  N = {vector(sample.normal)}",
        f"V = {vector(sample.view)}",
    ]
    if e.vertices:
        lines.append("gouraud: the vertices' terms interpolated with the pixel's weights")
    s_name, power = ("R.V", "(R.V)^n") if lighting.model == "phong" else ("N.H", "(N.H)^n")
    for part in sample.lights:
        light = part.light
        where = "d = inf" if part.distance is None else f"d = {number(part.distance)}"
        spot = f"  spot = {number(part.spot)}" if light.type == "spot" else ""
        lines.append(f"{light.name} ({light.type}): L = {vector(part.to_light)}  {where}  "
                     f"att = {number(part.attenuation)}{spot}")  # fmt: skip
        lines.append(f"  N.L = {number(part.n_dot_l)}  {s_name} = {number(part.s)}  "
                     f"{power} = {number(part.specular_factor)}")  # fmt: skip
        lines.append(f"  ambient = {vector(part.ambient)}  diffuse = {vector(part.diffuse)}")
        lines.append(f"  specular = {vector(part.specular)}")
    if not sample.lights:
        lines.append("no enabled light")
    lines.append(f"ke = {vector(sample.emission)}  ka*Ga = {vector(sample.global_ambient)}")
    lines.append(f"I = {vector(sample.unclamped)}  clamped {vector(e.color)}  "
                 f"8-bit {tuple(e.rgb8.tolist())}")  # fmt: skip
    lines.append(HINT)
    return lines


def window_point(
    world: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]
) -> tuple[float, float] | None:
    """Where world point `world` (3,) is drawn in a window of `size`: (x, y) pixels,
    bottom-left origin (pyglet's); None behind the eye."""
    clip = projection @ view @ np.append(np.asarray(world, dtype=np.float64), 1.0)
    if clip[3] <= 0:
        return None
    width, height = size
    return (clip[0] / clip[3] + 1) * width / 2, (clip[1] / clip[3] + 1) * height / 2
