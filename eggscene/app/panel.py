"""The picked pixel's panel: `eggscene explain`'s text for one point, compacted to a few
lines per light, as plain strings (laid out without GL; the window puts them in labels).

The numbers are formatted by the same functions as the command's text (`cpu.explain`'s
`number` and `vector`), from the same `cpu.explain.PixelExplanation`, and the terms are read
off the same table (`cpu.formula.TERMS`, `UNLIT`), so the two agree.
"""

from __future__ import annotations

from eggscene.app.layout import window_point as window_point  # its old home, kept
from eggscene.cpu.explain import LightPart, PixelExplanation, number, vector
from eggscene.cpu.formula import TERMS, UNLIT
from eggscene.scene import Scene

HINT = "Esc or a click on the background clears"


def panel_lines(e: PixelExplanation, scene: Scene) -> list[str]:
    """The panel for `e` (a surface point; the background has no panel): where, N and V,
    per light its terms (`TERMS`: its vectors on the light's line, its numbers on the next,
    its colours two a line), then the unlit terms and the sum."""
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
    for part in sample.lights:
        light, model = part.light, lighting.model
        lines.append(f"{light.name} ({light.type}): " + "  ".join(_pairs(part, "vector", model)))
        lines.append("  " + "  ".join(_pairs(part, "scalar", model)))
        colours = _pairs(part, "colour", model)
        lines += ["  " + "  ".join(colours[i : i + 2]) for i in range(0, len(colours), 2)]
    if not sample.lights:
        lines.append("no enabled light")
    lines.append("  ".join(f"{t.symbol} = {vector(getattr(sample, t.name))}" for t in UNLIT))
    lines.append(f"I = {vector(sample.unclamped)}  clamped {vector(e.color)}  "
                 f"8-bit {tuple(e.rgb8.tolist())}")  # fmt: skip
    lines.append(HINT)
    return lines


def _pairs(part: LightPart, kind: str, model: str) -> list[str]:
    """`symbol = value` of each of the light's terms of `kind` ('vector', 'scalar', 'colour');
    a directional light's distance (None) is inf."""
    out = []
    for t in TERMS:
        if t.kind == kind and t.applies(part.light):
            value = getattr(part, t.name)
            if kind != "scalar":
                text = vector(value)
            else:
                text = "inf" if value is None else number(value)
            out.append(f"{t.symbol_for(model)} = {text}")
    return out


