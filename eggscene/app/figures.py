"""The window's figures over the picture: Fig. 2's arrows at the picked point with their
names, Fig. 5's orbits of the lights with their angles, and where those labels may go (off
the HUD, the panel and each other)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from eggscene.app import compare_sides, layout
from eggscene.geometry.transform import angle_at
from eggscene.gl.overlay_shapes import fig2_length, fig5_labels, marker_color

if TYPE_CHECKING:  # annotations only: the window imports this module
    from eggscene.app.window import SceneWindow


def draw_fig2(window: SceneWindow, view: np.ndarray, projection: np.ndarray) -> None:
    """Fig. 2's arrows at the picked point and their names beside their tips."""
    explanation, arrows = window.picked.explanation, window.picked.arrows
    sample = explanation.sample if explanation is not None else None
    if sample is None or not arrows:
        return
    fov = window.scene.camera.fov_y
    window.overlays.draw_fig2(sample.point, arrows, fov, view, projection)
    eye = np.linalg.inv(view)[:3, 3]
    length = fig2_length(sample.point, eye, fov)
    size = compare_sides.overlay_size(window)
    tips = [layout.window_point(sample.point + 1.08 * length * d, view, projection, size)
            for _, d, _ in arrows]  # fmt: skip
    window.tips.place(place_texts(window, [(label, tip) for (label, _, _), tip
                                  in zip(arrows, tips, strict=True) if tip is not None]))
    window.tips.draw()


def taken_boxes(window: SceneWindow) -> list[layout.Box]:
    """The boxes of the HUD and the panel, which no other label may cover."""
    boxes = [window._hud_box] if window.show_hud else []
    return boxes + ([window._panel_back.box] if window.panel_text.labels else [])


def place_texts(window: SceneWindow, texts: list[tuple[str, tuple[float, float]]],
                taken: list[layout.Box] | None = None) -> list[tuple[str, tuple[float, float]]]:
    """`texts` at their points (top left), moved into the window and off the HUD, the
    panel and each other (names at one arrow tip spread apart)."""
    wanted = [(t, p, len(t) * window._char_width, window._line_height) for t, p in texts]
    return layout.place_labels(wanted, (window.width, window.height),
                               taken_boxes(window) if taken is None else taken, window.margin)


def draw_fig5(window: SceneWindow, view: np.ndarray, projection: np.ndarray) -> None:
    """Fig. 5 for the lights being dragged (every orbit light with `O`)."""
    dragged = set(window.input.dragging())
    orbits, texts = [], []
    for light in window.scene.lights:
        c = window.controls.lights.get(light.name)
        if c is None or not (window.state.orbits or light.name in dragged):
            continue
        # The live angles, plus the speed times the time for a moving light (as `position`).
        azimuth = c.azimuth + angle_at(c.speeds[0], window.time)
        elevation = c.elevation + angle_at(c.speeds[1], window.time)
        color = marker_color(light.diffuse, light.enabled)
        orbits.append((c.center, c.radius, azimuth, elevation, color))
        if window.show_hud:  # text, as the HUD's: none with the HUD off (H), arcs only
            texts += fig5_labels(c.center, c.radius, azimuth, elevation)
    if not orbits and not window.angles.labels:
        return
    window.overlays.draw_fig5(orbits, view, projection)
    size = compare_sides.overlay_size(window)
    placed = [(t, layout.window_point(p, view, projection, size)) for t, p in texts]
    tips = [(*p, len(t) * window._char_width, window._line_height)
            for t, p in window.tips.placed_texts()] if window.picked.arrows else []
    taken = taken_boxes(window) + [(x, y - h, w, h) for x, y, w, h in tips]
    window.angles.place(place_texts(window, [(t, p) for t, p in placed if p is not None], taken))
    window.angles.draw()
