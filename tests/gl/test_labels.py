"""eggscene.gl.labels on the headless context: lines that keep their labels and lay out only
what changed, text placed at window points, a text box whose backing follows its text."""

from __future__ import annotations

import pytest

FONT = ["DejaVu Sans Mono", "monospace"]


@pytest.fixture
def labels(gl_context):
    from eggscene.gl import labels

    return labels


def test_lines_keep_their_labels_and_change_only_what_changed(labels, monkeypatch):
    lines = labels.LabelLines(FONT, 10, 14)
    lines.show(["a", "b", "c"], 5, 100)
    first = list(lines.labels)
    assert lines.texts == ["a", "b", "c"]
    assert [(label.x, label.y) for label in first] == [(5, 100), (5, 86), (5, 72)]
    label_class, original = type(first[0]), type(first[0]).text
    assigned = []  # every text assignment: each lays a label out again

    def counted(self, value):
        assigned.append(value)
        original.fset(self, value)

    monkeypatch.setattr(label_class, "text", property(original.fget, counted))
    lines.show(["a", "B", "c"], 5, 100)
    assert lines.labels == first and lines.texts == ["a", "B", "c"]
    assert assigned == ["B"], "only the changed line's label is laid out again"
    lines.show(["a"], 5, 80)
    assert lines.labels == first[:1] and (first[0].x, first[0].y) == (5, 80)
    lines.clear()
    assert lines.labels == [] and lines.content_width == 0


def test_placed_text_is_at_its_window_point_rounded(labels):
    lines = labels.LabelLines(FONT, 10, 14)
    lines.place([("N", (10.4, 20.6)), ("V", (30.5, 40.0))])
    assert [(label.text, label.x, label.y) for label in lines.labels] == [
        ("N", 10, 21), ("V", 30, 40)  # round half to even, as Python's round
    ]  # fmt: skip


def test_a_text_boxs_backing_follows_its_text(labels):
    box = labels.TextBox(FONT, 10, 8, (255, 255, 255, 255), (0, 0, 0, 190), 400)
    box.layout(0, 400)
    assert box.back.box == (0, 0, 400, 16), "no text: two margins"
    box.set_text("one line")
    box.layout(30, 300)
    height = box.label.content_height
    assert height > 0
    assert box.back.box == (0, 30, 300, height + 16) and box.back.top == 30 + height + 16
    assert box.label.width == 300 - 16 and box.label.y == 38
    box.set_text("one line\nand another")
    box.layout(30, 300)
    assert box.label.content_height > height and box.back.box[3] == box.label.content_height + 16


def test_a_backing_moves_only_when_its_box_changes(labels):
    back = labels.Backing((0, 0, 0, 150))
    back.place((1, 2, 3, 4))
    rectangle = back.rectangle
    assert (rectangle.x, rectangle.y, rectangle.width, rectangle.height) == (1, 2, 3, 4)
    rectangle.x = 99  # not through place: the next same box must not touch it
    back.place((1, 2, 3, 4))
    assert rectangle.x == 99
    back.place((5, 2, 3, 4))
    assert rectangle.x == 5
