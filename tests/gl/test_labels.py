"""eggscene.gl.labels on the headless context: lines that keep their labels and lay out only
what changed, text placed at window points, a text box whose backing follows its text."""

from __future__ import annotations

import numpy as np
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


LINES = [
    "blue    az   35.0°  el   30.0°  r 3.00  point",
    "",
    "frame 12.3 ms (81 fps)  fill, paused",
    "N·L = 0.707  (kd Id) = [0.80, 0.40, 0.20]  … ×÷±",
    "egg at pixel 400,299: P = (0.12, -0.5, 1.25)",
]


@pytest.fixture
def framebuffer(gl_context):
    """A headless window of 320 x 240 (whose projection the text is drawn with) and an RGBA8
    framebuffer of its size, with a background of stripes to blend over."""
    import pyglet
    from pyglet import gl

    from eggscene.gl import headless
    from eggscene.gl.screen import read_framebuffer

    shared = pyglet.gl.current_context
    window = pyglet.window.Window(320, 240, visible=False)
    target = headless.Offscreen((320, 240))

    def drawn(draw) -> object:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        gl.glViewport(0, 0, 320, 240)
        gl.glEnable(gl.GL_SCISSOR_TEST)
        for i in range(8):
            gl.glScissor(40 * i, 0, 40, 240)
            gl.glClearColor(i / 7, 0.5 - i / 16, 0.3, 1.0)
            gl.glClear(gl.GL_COLOR_BUFFER_BIT)
        gl.glDisable(gl.GL_SCISSOR_TEST)
        draw()
        gl.glFinish()
        pixels = read_framebuffer(320, 240)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        return pixels

    try:
        yield drawn
    finally:
        target.close()
        window.close()
        shared.set_current()


def _pyglet_labels(lines, x, top, line_height, color, shadow=None):
    """What LabelLines drew before: a pyglet Label per line in a batch, the shadow's first."""
    import pyglet

    batches = []
    for dx, dy, c in ([(1, -1, shadow)] if shadow else []) + [(0, 0, color)]:
        batch = pyglet.graphics.Batch()
        keep = [pyglet.text.Label(line, x=x + dx, y=top + dy - i * line_height,
                                  font_name=FONT, font_size=10, anchor_y="top", batch=batch,
                                  color=c)  # fmt: skip
                for i, line in enumerate(lines)]
        batches.append((batch, keep))
    return batches


@pytest.mark.parametrize("x", [8, 57.25])  # the panel stands at a fractional x
def test_lines_draw_the_pixels_of_pyglets_labels_byte_for_byte(labels, framebuffer, x):
    shadow, color = (0, 0, 0, 255), (255, 255, 200, 255)
    lines = labels.LabelLines(FONT, 10, 15, shadow=shadow, color=color)
    lines.show(["placeholder", "to be", "changed"], 3, 50)
    lines.draw()  # drawn once before: the changed lines must come out as new ones
    lines.show(LINES, x, 230)
    ours = framebuffer(lines.draw)
    batches = _pyglet_labels(LINES, x, 230, 15, color, shadow)
    theirs = framebuffer(lambda: [batch.draw() for batch, _ in batches])
    assert (theirs != 0).any() and (ours != theirs[0, 0]).any()
    assert np.array_equal(ours, theirs)
    widths = [label.content_width for label in batches[-1][1]]
    assert [line.content_width for line in lines.labels] == widths


def test_placed_text_draws_the_pixels_of_labels_at_its_points(labels, framebuffer):
    import pyglet

    texts = [("N", (10.4, 200.6)), ("V", (30.5, 120.0)), ("az 123.4°", (200.0, 60.0))]
    lines = labels.LabelLines(FONT, 10, 15)
    lines.place(texts)
    ours = framebuffer(lines.draw)
    batch = pyglet.graphics.Batch()
    keep = [pyglet.text.Label(t, x=round(x), y=round(y), font_name=FONT, font_size=10,
                              anchor_y="top", batch=batch) for t, (x, y) in texts]  # fmt: skip
    theirs = framebuffer(batch.draw)
    assert keep and np.array_equal(ours, theirs)


def test_glyphs_on_several_textures_draw_as_labels_do(labels, framebuffer):
    import pyglet

    # At 150 pt a font's glyphs fill more than one of pyglet's atlas textures (512 x 512):
    # a line then holds runs of each, one draw a run, as a Label's boxes.
    lines = labels.LabelLines(FONT, 150, 70)
    lines.show(["ABCDEFGHIJKLMNOPQRSTUVWXYZ", "abcdefghijklmnopqrstuvwxyz0123456789"], 2, 238)
    # One line across both textures (lines that overlap, as these would at 150 pt, are
    # drawn line by line here and texture by texture in a batch: the window's never do).
    text = ["Azy9B"]
    lines.show(text, 2, 238)
    assert len(lines.glyphs.textures) > 1
    assert len(lines.labels[0].runs) > 1
    ours = framebuffer(lines.draw)
    batch = pyglet.graphics.Batch()
    keep = [pyglet.text.Label(t, x=2, y=238 - 70 * i, font_name=FONT, font_size=150,
                              anchor_y="top", batch=batch) for i, t in enumerate(text)]  # fmt: skip
    theirs = framebuffer(batch.draw)
    assert keep and np.array_equal(ours, theirs)
