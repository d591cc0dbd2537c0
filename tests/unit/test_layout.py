"""eggscene.app.layout: the window's text inside the window and off each other, the HUD's
mode by the window's height too, a window that fits its screen."""

from __future__ import annotations

import pytest

from eggscene.app import layout

SIZE = (500, 400)


def _boxes(placed, w, h):
    return [(x, y - h, w, h) for _, (x, y) in placed]


def test_labels_at_the_right_edge_are_moved_in_not_cut():
    placed = layout.place_labels([("az 123.4", (480, 200), 64, 14)], SIZE, margin=8)
    ((_, (x, y)),) = placed
    assert x + 64 <= SIZE[0] - 8 and y == 200


def test_names_at_one_arrow_tip_are_spread_apart():
    """N, R and L at the same tip (the light straight above the point): one under another."""
    wanted = [(name, (200, 150), 48, 14) for name in ("N", "R blue", "L blue")]
    placed = layout.place_labels(wanted, SIZE, margin=8)
    assert [t for t, _ in placed] == ["N", "R blue", "L blue"]
    boxes = _boxes(placed, 48, 14)
    assert not any(layout.overlaps(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
    assert all(abs(y - 150) <= 2 * 14 for _, (_, y) in placed)  # still beside the tip


def test_labels_keep_off_the_hud_and_the_panel_and_inside_the_window():
    hud, panel = (0, 360, 260, 40), (200, 8, 292, 200)
    wanted = [(f"label {k}", (x, y), 56, 14) for k, (x, y) in enumerate(
        [(10, 395), (250, 100), (490, 390), (-20, 5), (300, 210), (100, 380)])]  # fmt: skip
    placed = layout.place_labels(wanted, SIZE, [hud, panel], margin=8)
    boxes = _boxes(placed, 56, 14)
    assert len(placed) == len(wanted)  # there is room for every one
    for box in boxes:
        assert layout.inside(box, SIZE)
        assert not layout.overlaps(box, hud) and not layout.overlaps(box, panel)
    assert not any(layout.overlaps(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


def test_a_label_with_no_room_is_dropped():
    everything = (0, 0, *SIZE)
    assert layout.place_labels([("x", (100, 100), 10, 14)], SIZE, [everything]) == []


def test_the_panel_is_wrapped_to_the_window_and_cut_to_its_height():
    lines = ["a" * 30, "b" * 10, "c" * 10, "d" * 10]
    assert layout.fit_lines(lines, 12, 10, "...") == ["a" * 12] * 2 + ["a" * 6, "b" * 10,
                                                                       "c" * 10, "d" * 10]
    assert layout.fit_lines(lines, 12, 4, "... more") == ["a" * 12, "a" * 12, "a" * 6, "... more"]


@pytest.mark.parametrize(("size", "lines", "mode"), [
    ((1000, 1000), 16, "full"), ((500, 900), 16, "compact"), ((1000, 600), 16, "compact"),
    ((1000, 600), 12, "full"),
])  # fmt: skip
def test_the_hud_opens_compact_on_a_narrow_or_a_low_window(size, lines, mode):
    assert layout.hud_mode(*size, lines, 15) == mode


def test_a_window_larger_than_its_screen_is_shrunk_keeping_its_shape():
    assert layout.fit_screen((800, 800), (1024, 768)) == (691, 691)
    assert layout.fit_screen((1200, 600), (1280, 1024)) == (1152, 576)
    assert layout.fit_screen((800, 800), (1920, 1200)) == (800, 800)  # never grown
    assert layout.fit_screen((800, 800), None) == (800, 800)
