"""The HUD's text, from the app's state: plain strings, so it is tested without a window.

Angles are shown in degrees (radians inside, see STYLE.md): azimuth in [0, 360), elevation
in (-180, 180], so that a light below the equator reads -10 rather than 350.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass

from eggscene.app.controllers import SceneControls
from eggscene.app.input import KEYS
from eggscene.app.live import resolutions


@dataclass(frozen=True)
class View:
    """What the window shows besides the scene: the toggles and the polygon mode."""

    paused: bool = False
    hud: str = "full"  # one of HUD_MODES
    markers: bool = True
    normals: bool = False
    orbits: bool = False  # Fig. 5 for every orbit light, not only the one dragged
    polygon_mode: str = "fill"


HUD_MODES = ("full", "compact", "off")  # the order `H` cycles them in
SMALL = 600  # px: a window narrower or lower than this opens with the compact HUD


def default_hud(width: int, height: int) -> str:
    """'compact' on a small window (the full HUD would cover most of it), else 'full'."""
    return "compact" if min(width, height) < SMALL else "full"


def next_hud(mode: str) -> str:
    return HUD_MODES[(HUD_MODES.index(mode) + 1) % len(HUD_MODES)]


def degrees(angle: float) -> float:
    """Radians -> degrees in [0, 360)."""
    return math.degrees(angle) % 360.0


def signed_degrees(angle: float) -> float:
    """Radians -> degrees in (-180, 180]."""
    d = degrees(angle)
    return d - 360.0 if d > 180.0 else d


def orbit_text(azimuth: float, elevation: float, radius: float) -> str:
    return (
        f"az {degrees(azimuth):6.1f}\N{DEGREE SIGN}  el {signed_degrees(elevation):6.1f}"
        f"\N{DEGREE SIGN}  r {radius:.2f}"
    )


def frame_text(seconds: float | None) -> str:
    if not seconds or seconds <= 0:
        return "frame --"
    return f"frame {seconds * 1000:.1f} ms ({1 / seconds:.0f} fps)"


def pack(items: Sequence[str], columns: int, sep: str = "  ") -> list[str]:
    """`items` joined by `sep` into as few lines of at most `columns` characters as fit
    (an item longer than a line gets a line of its own)."""
    lines: list[str] = []
    for item in items:
        if lines and len(lines[-1]) + len(sep) + len(item) <= columns:
            lines[-1] += sep + item
        else:
            lines.append(item)
    return lines


def wrap(text: str, columns: int) -> str:
    """`text` with each line broken to at most `columns` characters, inside words if need
    be: error lines start with a file path, which has no spaces to break at."""
    width = max(columns, 8)
    return "\n".join(
        "\n".join(textwrap.wrap(line, width, break_on_hyphens=False) or [""])
        for line in text.splitlines()
    )


def hud_lines(
    controls: SceneControls,
    frame_seconds: float | None,
    view: View,
    bindings: Sequence[str] = (),
    columns: int = 80,
    dragging: Sequence[str] = (),
) -> list[str]:
    """The HUD, one string per line. Full: title, lights, camera, frame time and the drawing
    state (polygon mode, shading, model, resolutions), then the mouse bindings and the keys
    packed into lines of at most `columns` characters. Compact: the title, the frame time and
    the lights being `dragged`. Off: none."""
    if view.hud == "off":
        return []
    scene = controls.scene
    lines = [scene.title]
    width = max([len("camera")] + [len(light.name) for light in scene.lights])
    for light in scene.lights:
        if view.hud == "compact" and light.name not in dragging:
            continue
        name = light.name.ljust(width)
        off = f"  {light.type}" + ("" if light.enabled else "  (off)")
        c = controls.lights.get(light.name)
        if c is not None:
            lines.append(f"{name}  {orbit_text(c.azimuth, c.elevation, c.radius)}{off}")
        elif light.position is None:  # a directional light given by its direction
            x, y, z = light.travel_direction()
            lines.append(f"{name}  towards ({x:.2f}, {y:.2f}, {z:.2f}){off}")
        else:
            x, y, z = light.world_position()
            lines.append(f"{name}  fixed at ({x:g}, {y:g}, {z:g}){off}")
    if view.hud == "compact":
        lines.insert(1, frame_text(frame_seconds))
        return lines
    lines.append(f"{'camera'.ljust(width)}  {orbit_text(*controls.camera.angles())}")
    state = [view.polygon_mode]
    if view.paused:
        state.append("paused")
    lines.append(f"{frame_text(frame_seconds)}  {', '.join(state)}")
    lighting = scene.lighting
    drawn = [f"shading {lighting.shading}", f"model {lighting.model}", *resolutions(scene)]
    lines.extend(pack(drawn, columns))
    lines.append("")
    lines.extend(pack(bindings, columns))
    lines.extend(pack([f"{key.shown} {key.help}" for key in KEYS], columns))
    return lines


def text_scale(window_scale: float) -> float:
    """How much the HUD's text and margins grow on a HiDPI display: pyglet's `Window.scale`
    (the display's dpi / 96), never below 1 and at most 4."""
    return min(max(float(window_scale), 1.0), 4.0)
