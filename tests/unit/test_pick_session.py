"""eggscene.app.pick_session without a window: which clicks pick, the kept point explained
again only when something moved, the panel's layout throttled during a drag."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from eggscene import load_scene
from eggscene.app.pick_session import PANEL_REFRESH, PickSession

ROOT = Path(__file__).resolve().parents[2]
SIZE = (64, 64)


@pytest.fixture(scope="module")
def scene():
    return load_scene(ROOT / "scenes" / "two_lights.yaml")


def test_a_plain_click_does_not_pick_ctrl_or_e_does():
    session = PickSession()
    assert not session.press(3, 4, ctrl=False) and session.take_request() is None
    assert not session.release(), "a plain click's release is the controls'"
    assert session.press(3, 4, ctrl=True)
    assert session.picking and session.take_request() == (3, 4)
    assert session.take_request() is None, "asked for once"
    assert session.release() and not session.picking
    session.arm()
    assert session.press(5, 6, ctrl=False) and not session.armed, "E arms one click only"
    assert session.release()
    assert not session.press(5, 6, ctrl=False)


def test_the_background_picks_nothing(scene):
    session = PickSession()
    assert session.explain_at(scene, (0, 0), SIZE, 0.0) is None
    assert session.kept is None and not session.print_pending


def test_a_picked_point_is_explained_again_only_when_something_moves(scene):
    session = PickSession()
    e = session.explain_at(scene, (32, 32), SIZE, 0.0)
    assert e is not None and e.object == "egg"
    assert session.kept is not None and session.print_pending
    view = scene.camera.view_matrix()
    positions = {light.name: light.world_position() for light in scene.lights}
    lives = []

    def live():
        lives.append(1)
        return scene

    assert session.follow(scene, live, view, positions, 0.0)
    assert session.updates == 1 and session.stale and session.scene is scene
    assert session.explanation.object == "egg"
    assert {label for label, _, _ in session.arrows} >= {"N", "V"}
    assert not session.follow(scene, live, view, positions, 0.0), "nothing moved"
    assert session.updates == 1 and len(lives) == 1, "and the live scene was not even built"
    moved = {**positions, scene.lights[0].name: positions[scene.lights[0].name] + 1.0}
    assert session.follow(scene, live, view, moved, 0.0)
    assert session.updates == 2
    turned = view.copy()
    turned[0, 3] += 0.5  # the camera moved
    assert session.follow(scene, live, turned, moved, 0.0) and session.updates == 3


def test_a_reload_without_the_object_clears_the_pick(scene):
    session = PickSession()
    session.explain_at(scene, (32, 32), SIZE, 0.0)
    empty = dataclasses.replace(scene, objects=())
    view = scene.camera.view_matrix()
    assert not session.follow(empty, lambda: empty, view, {}, 0.0)
    assert session.kept is None and session.explanation is None and session.arrows == []


def test_the_panel_is_laid_out_at_most_every_refresh_during_a_drag(scene):
    session = PickSession()
    assert not session.layout_due(dragging=False, now=0.0), "nothing explained yet"
    session.explain_at(scene, (32, 32), SIZE, 0.0)
    view = scene.camera.view_matrix()
    session.follow(scene, lambda: scene, view, {}, 0.0)
    assert session.layout_due(dragging=True, now=10.0)
    assert not session.layout_due(dragging=True, now=10.0), "laid out: not stale any more"
    session.stale = True  # explained again during the drag
    assert not session.layout_due(dragging=True, now=10.0 + PANEL_REFRESH / 2)
    assert session.layout_due(dragging=True, now=10.0 + PANEL_REFRESH / 2, force=True)
    session.stale = True
    assert session.layout_due(dragging=False, now=10.0 + PANEL_REFRESH / 2), "drag over"


def test_a_drag_that_ends_with_a_point_picked_prints_the_panel(scene):
    session = PickSession()
    session.drag_ended()
    assert not session.print_pending, "nothing picked: nothing to print"
    session.explain_at(scene, (32, 32), SIZE, 0.0)
    session.print_pending = False
    session.drag_ended()
    assert session.print_pending
