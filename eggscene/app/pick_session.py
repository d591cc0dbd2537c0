"""The picked point in the window, as a plain object (no GL, no pyglet): the window feeds it
clicks and frames, it says what to explain and when the panel is due.

Ctrl+click, or E then a click, asks for a point; the next frame reads the depth there and
the CPU reference explains what is drawn (`explain.pick`); then, when a light, the camera or
the object moves, only that point is explained again (`explain.explain_kept`), not the
whole frame.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from eggscene.gl.overlay_shapes import fig2_arrows
from eggscene.scene import Scene

if TYPE_CHECKING:  # imported when a point is first picked: not on the window's first frame
    from eggscene.cpu import explain

# Seconds between re-layouts of the panel's text during a drag: laying out its labels is
# most of a drag frame's extra cost; the numbers and Fig. 2 stay live every frame, and the
# text catches up at the latest when the drag ends.
PANEL_REFRESH = 0.1


class PickSession:
    """What is picked and what the window owes it: the point asked for, the kept point and
    its latest explanation, Fig. 2's arrows, whether the panel's text is stale."""

    def __init__(self) -> None:
        self.request: tuple[int, int] | None = None  # window point, bottom-left origin
        self.armed = False  # E was pressed: the next left click picks
        self.picking = False  # the left button went down to pick: its drag moves nothing
        self.kept: explain.Kept | None = None
        self.explanation: explain.PixelExplanation | None = None
        self.scene: Scene | None = None  # the scene `explanation` is of (the panel's)
        self.arrows: list = []  # `fig2_arrows` of the explanation
        self.updates = 0  # how many times the point was explained again (tests, bench)
        self.print_pending = False  # print the panel once it is up to date (a pick, a drag's end)
        self.stale = False  # the explanation changed since the panel's text was laid out
        self._laid = 0.0  # perf_counter of the last layout
        self._key: tuple | None = None  # what the explanation was computed for

    def arm(self) -> None:
        self.armed = True

    def press(self, x: int, y: int, ctrl: bool) -> bool:
        """The left button went down at window point (x, y): True when that asks for a pick
        (Ctrl held, or armed by E), which then moves nothing."""
        if not (ctrl or self.armed):
            return False
        self.armed, self.picking = False, True
        self.request = (x, y)
        return True

    def release(self) -> bool:
        """The left button came up: True when it was a pick's."""
        picking, self.picking = self.picking, False
        return picking

    def take_request(self) -> tuple[int, int] | None:
        """The point asked for since the last frame, once."""
        request, self.request = self.request, None
        return request

    def clear(self) -> None:
        self.kept, self.explanation, self.scene, self._key, self.arrows = None, None, None, None, []

    def explain_at(
        self, scene: Scene, pixel: tuple[int, int], size: tuple[int, int], time: float
    ) -> explain.PixelExplanation | None:
        """Pick `pixel` (top-left origin) of `scene` drawn at `size`: its explanation, kept
        and followed from now on; None (and nothing kept) where the CPU reference sees the
        background (a silhouette pixel the rasterisers split)."""
        from eggscene.cpu import explain

        e, kept = explain.pick(scene, pixel, size, time)
        if kept is None or e.sample is None:
            self.clear()
            return None
        self.kept, self._key, self.print_pending = kept, None, True
        return e

    def follow(
        self,
        scene: Scene,
        live: Callable[[], Scene],
        view: np.ndarray,
        positions: Mapping[str, np.ndarray],
        time: float,
    ) -> bool:
        """Explain the kept point again in `live()` (the scene as drawn) if a light, the
        camera (`view`) or the object of `scene` (the controls') moved since; True when it
        did. A reload that took the object away clears the pick."""
        if self.kept is None:
            return False
        items = scene.draw_items(time)
        key = (id(scene), view.tobytes(),
               tuple((n, p.tobytes()) for n, p in sorted(positions.items())),
               items[self.kept.item].model_matrix.tobytes() if self.kept.item < len(items)
               else None)  # fmt: skip
        if key == self._key:
            return False
        self._key = key
        if self.kept.item >= len(items):
            self.clear()
            return False
        from eggscene.cpu import explain

        drawn = live()
        self.explanation = explain.explain_kept(drawn, self.kept, time)
        self.updates += 1
        sample = self.explanation.sample
        self.arrows = fig2_arrows(sample, drawn.lighting.model) if sample is not None else []
        self.scene, self.stale = drawn, True
        return True

    def drag_ended(self) -> None:
        """A drag ended with a point picked: its final numbers are printed."""
        if self.kept is not None:
            self.print_pending = True

    def layout_due(self, dragging: bool, now: float, force: bool = False) -> bool:
        """Whether the panel's text is to be laid out again now (`now`: perf_counter): when
        the explanation changed, during a drag at most every PANEL_REFRESH seconds unless
        `force`. True marks it laid out."""
        if not self.stale or self.explanation is None:
            return False
        if not force and dragging and now - self._laid < PANEL_REFRESH:
            return False
        self.stale, self._laid = False, now
        return True
