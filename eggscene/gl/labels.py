"""The window's text: lines of single-line labels (the HUD, the pick's panel, the names at
Fig. 2's tips and Fig. 5's angles) and a wrapped text box along the bottom (the scene's
problems, a message), each on an optional dark backing.

Laying out a label is what text costs, and assigning a label's text, width or position lays
it out again even to the same value; so each setter here touches only what changed, and a
backing rectangle is moved only when its box changes (each assignment re-uploads its
vertices).
"""

from __future__ import annotations

from collections.abc import Sequence

import pyglet.shapes
import pyglet.text

from eggscene.gl.screen import Batch

Color = tuple[int, int, int, int]
Box = tuple[float, float, float, float]  # x, y (bottom-left), width, height; window pixels


class Backing:
    """A dark rectangle behind some text, moved only when its box changes."""

    def __init__(self, color: Color) -> None:
        self.rectangle = pyglet.shapes.Rectangle(0, 0, 1, 1, color=color)
        self.box: Box = (0, 0, 1, 1)

    def place(self, box: Box) -> None:
        if box != self.box:
            self.box = box
            self.rectangle.position = box[:2]
            self.rectangle.width, self.rectangle.height = box[2:]

    @property
    def top(self) -> float:
        return self.box[1] + self.box[3]

    def draw(self) -> None:
        self.rectangle.draw()


class LabelLines:
    """Lines of text, one single-line label each, drawn as one batch: when one line changes
    (a dragged light's), only its label is laid out again."""

    def __init__(self, font: Sequence[str], font_size: float, line_height: float,
                 shadow: Color | None = None,
                 color: Color = (255, 255, 255, 255)) -> None:  # fmt: skip
        """`shadow`: a copy of the text in that colour one pixel down and right, drawn first,
        which keeps it readable over any picture without a backing darkening the picture."""
        self.font, self.font_size, self.line_height = list(font), font_size, line_height
        self.color = color
        self.batch = Batch()
        self.labels: list[pyglet.text.Label] = []
        self.shadow = None if shadow is None else LabelLines(font, font_size, line_height,
                                                              color=shadow)  # fmt: skip

    @property
    def texts(self) -> list[str]:
        return [label.text for label in self.labels]

    @property
    def content_width(self) -> float:
        return max((label.content_width for label in self.labels), default=0)

    def show(self, lines: Sequence[str], x: float, top: float) -> None:
        """Show `lines` from `top` down at `x` (window pixels), touching only the labels
        that change."""
        if self.shadow is not None:
            self.shadow.show(lines, x + 1, top - 1)
        labels = self.labels
        while len(labels) > len(lines):
            labels.pop().delete()
        for i, line in enumerate(lines):
            y = top - i * self.line_height
            if i == len(labels):
                labels.append(pyglet.text.Label(
                    line, x=x, y=y, font_name=self.font, font_size=self.font_size,
                    anchor_y="top", batch=self.batch, color=self.color,
                ))  # fmt: skip
                continue
            label = labels[i]
            if label.text != line:
                label.text = line
            if (label.x, label.y) != (x, y):
                label.position = (x, y, 0)

    def place(self, texts: Sequence[tuple[str, tuple[float, float]]]) -> None:
        """Show each (text, (x, y)) with its top-left corner at that window point, rounded
        to the pixel."""
        self.show([text for text, _ in texts], 0, 0)
        for label, (_, (x, y)) in zip(self.labels, texts, strict=True):
            if (label.x, label.y) != (round(x), round(y)):
                label.position = (round(x), round(y), 0)
        if self.shadow is not None:
            self.shadow.place([(text, (x + 1, y - 1)) for text, (x, y) in texts])

    def placed_texts(self) -> list[tuple[str, tuple[float, float]]]:
        """(text, (x, y) its top left) of each label shown."""
        return [(label.text, (label.x, label.y)) for label in self.labels]

    def clear(self) -> None:
        self.show([], 0, 0)

    def draw(self) -> None:
        if self.shadow is not None:
            self.shadow.draw()
        self.batch.draw()


class TextBox:
    """Wrapped text along the window's bottom, across its width, on a dark backing: its
    label's bottom one margin above the box's."""

    def __init__(self, font: Sequence[str], font_size: float, margin: int, color: Color,
                 back: Color, width: int) -> None:  # fmt: skip
        self.margin = margin
        self.label = pyglet.text.Label(
            "", x=margin, y=margin, font_name=list(font), font_size=font_size, multiline=True,
            width=max(width - 2 * margin, 16), anchor_y="bottom", color=color,
        )  # fmt: skip
        self.back = Backing(back)

    @property
    def text(self) -> str:
        return self.label.text

    def set_text(self, text: str) -> None:
        if self.label.text != text:
            self.label.text = text

    def layout(self, bottom: float, width: int) -> None:
        """Put the box at `bottom` (window pixels) across a window `width` wide; its height
        follows its text (two margins when it has none)."""
        m = self.margin
        label_width, y = max(width - 2 * m, 16), bottom + m
        if self.label.width != label_width:
            self.label.width = label_width
        if self.label.y != y:
            self.label.y = y
        height = (self.label.content_height if self.label.text else 0) + 2 * m
        self.back.place((0, bottom, width, height))

    def draw(self) -> None:
        self.back.draw()
        self.label.draw()
