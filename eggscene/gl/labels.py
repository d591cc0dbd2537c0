"""The window's text: lines of single-line text (the HUD, the pick's panel, the names at
Fig. 2's tips and Fig. 5's angles) and a wrapped text box along the bottom (the scene's
problems, a message), each on an optional dark backing.

Laying out a pyglet `Label` is what text cost (some 0.3 to 0.7 ms a label on llvmpipe's
machine, the whole document flowed and its vertex list made anew, even for one changed
digit), and a drag changes several lines every frame. So `LabelLines` does not use labels:
each `TextLine` turns its text into glyph quads from a per-font table when its text changes
(numpy, some microseconds a line), and a `LabelLines` draws all its lines, its shadow's
first, with one upload and one draw (a draw per glyph texture), through pyglet's own text
program with the very attribute values a `Label` would give it, so that the pixels are a
Label's, byte for byte (tests/gl/test_labels.py holds them to it). A backing rectangle is
moved only when its box changes (each assignment re-uploads its vertices).
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pyglet.font
import pyglet.text
from pyglet import gl
from pyglet.graphics.vertexarray import VertexArray
from pyglet.graphics.vertexbuffer import BufferObject

from eggscene.gl.raw import check, raw

if TYPE_CHECKING:
    import pyglet.shapes

Color = tuple[int, int, int, int]
Box = tuple[float, float, float, float]  # x, y (bottom-left), width, height; window pixels


class Backing:
    """A dark rectangle behind some text, moved only when its box changes; made at its first
    draw (pyglet.shapes, its module and its program, wait until a window shows one)."""

    def __init__(self, color: Color) -> None:
        self.color = color
        self.box: Box = (0, 0, 1, 1)
        self._rectangle: pyglet.shapes.Rectangle | None = None

    @property
    def rectangle(self) -> pyglet.shapes.Rectangle:
        if self._rectangle is None:
            import pyglet.shapes

            self._rectangle = pyglet.shapes.Rectangle(*self.box, color=self.color)
        return self._rectangle

    def place(self, box: Box) -> None:
        if box != self.box:
            self.box = box
            if self._rectangle is not None:
                self._rectangle.position = box[:2]
                self._rectangle.width, self._rectangle.height = box[2:]

    @property
    def top(self) -> float:
        return self.box[1] + self.box[3]

    def draw(self) -> None:
        self.rectangle.draw()


# The attributes of pyglet's text program (pyglet.text.layout's `layout_vertex_source`),
# as (name, first float, floats) in the one float32 row per vertex; its `colors` are 4
# normalized bytes in a buffer of their own, as a Label's.
_ATTRIBUTES = (("position", 0, 3), ("tex_coords", 3, 3), ("translation", 6, 3),
               ("view_translation", 9, 3), ("anchor", 12, 2), ("rotation", 14, 1),
               ("visible", 15, 1))  # fmt: skip
_FLOATS = 16  # per vertex
_USE_PROGRAM = raw(gl.glUseProgram)
_UNIFORM_1I = raw(gl.glUniform1i)
_ACTIVE_TEXTURE = raw(gl.glActiveTexture)
_ENABLE, _DISABLE = raw(gl.glEnable), raw(gl.glDisable)
_BLEND_FUNC = raw(gl.glBlendFunc)
_BIND_VERTEX_ARRAY = raw(gl.glBindVertexArray)
_BIND_TEXTURE = raw(gl.glBindTexture)
_DRAW_ELEMENTS = raw(gl.glDrawElements)
LAYOUTS = 512  # laid-out lines a font keeps (a few hundred kB at most)
_QUAD = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)  # a glyph's two triangles, as a Label's


class _GlyphTable:
    """A font's glyphs as arrays, for laying out a line with numpy: each glyph's vertex rows
    relative to its pen position (corners, texture coordinates), its texture and its
    advance, rounded as pyglet rounds it."""

    def __init__(self, font: pyglet.font.base.Font) -> None:
        self.font = font
        self.ascent = font.ascent
        self._index: dict[int, int] = {}
        self._glyphs: list[pyglet.font.base.Glyph] = []  # kept: the index is by id
        self.blocks = np.zeros((0, 4, _FLOATS), np.float32)  # (G, 4 corners, _FLOATS)
        self.advance = np.zeros(0, np.float64)
        self.owner = np.zeros(0, np.intp)  # the index of each glyph's texture in `textures`
        self.textures: list[object] = []
        self.space = int(self.indices(font.get_glyphs(" ")[0])[0])  # drawn as nothing
        self._laid: dict[str, tuple[np.ndarray, list[tuple[object, int]], int]] = {}

    def indices(self, glyphs: Sequence[pyglet.font.base.Glyph]) -> np.ndarray:
        index = self._index
        try:
            return np.array([index[id(g)] for g in glyphs], np.intp)
        except KeyError:
            pass
        added = []
        for glyph in glyphs:
            if id(glyph) not in index:
                index[id(glyph)] = len(self._glyphs)
                self._glyphs.append(glyph)
                added.append(glyph)
                if not any(glyph.owner is t for t in self.textures):
                    self.textures.append(glyph.owner)
        blocks = np.zeros((len(added), 4, _FLOATS), np.float32)
        for row, glyph in zip(blocks, added, strict=True):
            x0, y0, x1, y1 = glyph.vertices
            row[:, 0:2] = ((x0, y0), (x1, y0), (x1, y1), (x0, y1))  # as _GlyphBox.place
            row[:, 3:6] = np.reshape(glyph.tex_coords, (4, 3))
            row[:, 15] = 1.0  # visible
        owners = [next(i for i, t in enumerate(self.textures) if g.owner is t) for g in added]
        self.blocks = np.concatenate([self.blocks, blocks])
        self.advance = np.concatenate([self.advance, [g.advance for g in added]])
        self.owner = np.concatenate([self.owner, np.array(owners, np.intp)])
        return np.array([index[id(g)] for g in glyphs], np.intp)

    def layout(self, text: str) -> tuple[np.ndarray, list[tuple[object, int]], int]:
        """`text` as one line, laid out as pyglet's `TextLayout` lays out a single-line,
        left-anchored, top-anchored label (`_GlyphBox.place`): (vertex rows (4 n, _FLOATS)
        float32 without the translation, [(texture, glyphs)] runs in order, the width in
        pixels, the label's `content_width`). The rows are shared: copy before changing.

        The last LAYOUTS texts are kept: a shadow lays out its text's very line again, and a
        dragged value comes back to the numbers it showed."""
        laid = self._laid.pop(text, None)
        if laid is None:
            laid = self._layout(text)
            if len(self._laid) >= LAYOUTS:
                del self._laid[next(iter(self._laid))]  # the least recently used
        self._laid[text] = laid
        return laid

    def _layout(self, text: str) -> tuple[np.ndarray, list[tuple[object, int]], int]:
        glyphs, offsets = self.font.get_glyphs(text)
        n = len(glyphs)
        if n == 0:
            return np.zeros((0, _FLOATS), np.float32), [], 0
        index = self.indices(glyphs)
        zero = offsets[0]
        if all(p is zero for p in offsets) and not (zero.x_offset or zero.y_offset
                                                     or zero.x_advance):  # fmt: skip
            x_offset = y_offset = 0.0  # pyglet's own shaping: one zero position for all
            step = np.round(self.advance[index])  # rounded, as pyglet's advance
        else:  # harfbuzz's: each glyph its own
            shift = np.array([(p.x_offset, p.y_offset, p.x_advance) for p in offsets], np.float64)
            x_offset, y_offset = np.round(shift[:, 0]), np.round(shift[:, 1])
            step = np.round(self.advance[index] + shift[:, 2])
        pen = np.cumsum(step) - step  # along the line, pixels: integers
        rows = self.blocks[index]
        box: float | np.ndarray = 0.0
        if len(self.textures) > 1:
            # A new box (a run of one texture) starts its pen at 0 and carries where it
            # starts in `anchor` (the sum of the rounded advances before it: exact).
            owner = self.owner[index]
            first = np.flatnonzero(np.diff(owner, prepend=-1))
            box = np.repeat(pen[first], np.diff(np.append(first, n)))
            rows[:, :, 12] = box[:, None]
        rows[:, :, 0] += (pen - box + x_offset)[:, None]
        rows[:, :, 1] += (round(-self.ascent) + y_offset) * np.ones((n, 1))
        # A space's quad is one transparent pixel: blended, it leaves every pixel as it was,
        # and drawn it costs llvmpipe a triangle pair's setup (a quarter of the HUD's glyphs).
        kept = index != self.space
        rows, index = rows[kept], index[kept]
        owner = self.owner[index]
        first = np.flatnonzero(np.diff(owner, prepend=-1))  # where each run begins
        counts = np.diff(np.append(first, len(index)))
        runs = [(self.textures[owner[i]], int(c)) for i, c in zip(first, counts, strict=True)]
        return rows.reshape(4 * len(index), _FLOATS), runs, int(step.sum())


_tables: dict[tuple[tuple[str, ...], float], _GlyphTable] = {}


def _table(font: Sequence[str], font_size: float) -> _GlyphTable:
    """The glyph table of a font as a Label with that `font_name` and `font_size` loads it
    (pyglet keeps the font, and its glyph textures, for the process)."""
    key = (tuple(font), font_size)
    if key not in _tables:
        _tables[key] = _GlyphTable(pyglet.font.load(list(font), font_size))
    return _tables[key]


class TextLine:
    """One line of text at (x, y), its top-left corner in window pixels: what a
    `pyglet.text.Label(text, x=x, y=y, anchor_y="top")` shows. Assigning `text` lays it out
    (only when it changes); moving it changes only its translation."""

    def __init__(self, lines: LabelLines, text: str, x: float, y: float) -> None:
        self._lines = lines
        self._text: str | None = None
        self.x, self.y = x, y
        self.text = text

    @property
    def text(self) -> str:
        return self._text or ""

    @text.setter
    def text(self, value: str) -> None:
        self._text = value
        self.rows, self.runs, self.content_width = self._lines.glyphs.layout(value)
        self._placed: np.ndarray | None = None
        self._lines.dirty = True

    def move(self, x: float, y: float) -> None:
        if (self.x, self.y) != (x, y):
            self.x, self.y = x, y
            self._placed = None
            self._lines.dirty = True

    def placed(self) -> np.ndarray:
        """Its vertex rows with its translation, (4 glyphs, _FLOATS) float32."""
        if self._placed is None:
            self._placed = self.rows.copy()
            self._placed[:, 6] = self.x
            self._placed[:, 7] = self.y
        return self._placed


class LabelLines:
    """Lines of text, a `TextLine` each, drawn together: when one line changes (a dragged
    light's), only its glyphs are laid out again, and the frame uploads the lines once and
    draws them with one call."""

    def __init__(self, font: Sequence[str], font_size: float, line_height: float,
                 shadow: Color | None = None,
                 color: Color = (255, 255, 255, 255)) -> None:  # fmt: skip
        """`shadow`: a copy of the text in that colour one pixel down and right, drawn first,
        which keeps it readable over any picture without a backing darkening the picture."""
        self.font, self.font_size, self.line_height = list(font), font_size, line_height
        self.color = color
        self.glyphs = _table(font, font_size)
        self.labels: list[TextLine] = []
        self.dirty = False
        self.shadow = None if shadow is None else LabelLines(font, font_size, line_height,
                                                              color=shadow)  # fmt: skip
        self._gl: _TextBuffers | None = None  # made at the first draw, in its context

    @property
    def texts(self) -> list[str]:
        return [label.text for label in self.labels]

    @property
    def content_width(self) -> float:
        return max((label.content_width for label in self.labels), default=0)

    def show(self, lines: Sequence[str], x: float, top: float) -> None:
        """Show `lines` from `top` down at `x` (window pixels), laying out only the lines
        whose text changes."""
        if self.shadow is not None:
            self.shadow.show(lines, x + 1, top - 1)
        self._set_texts(lines)
        for i, label in enumerate(self.labels):
            label.move(x, top - i * self.line_height)

    def _set_texts(self, lines: Sequence[str]) -> None:
        """These lines' texts (not their shadow's), new lines at (0, 0)."""
        labels = self.labels
        if len(labels) > len(lines):
            del labels[len(lines):]
            self.dirty = True
        for i, line in enumerate(lines):
            if i == len(labels):
                labels.append(TextLine(self, line, 0, 0))
            elif labels[i].text != line:
                labels[i].text = line

    def place(self, texts: Sequence[tuple[str, tuple[float, float]]]) -> None:
        """Show each (text, (x, y)) with its top-left corner at that window point, rounded
        to the pixel."""
        self._set_texts([text for text, _ in texts])
        for label, (_, (x, y)) in zip(self.labels, texts, strict=True):
            label.move(round(x), round(y))
        if self.shadow is not None:
            self.shadow.place([(text, (x + 1, y - 1)) for text, (x, y) in texts])

    def placed_texts(self) -> list[tuple[str, tuple[float, float]]]:
        """(text, (x, y) its top left) of each line shown."""
        return [(label.text, (label.x, label.y)) for label in self.labels]

    def clear(self) -> None:
        self.show([], 0, 0)

    def _vertices(self) -> tuple[np.ndarray, tuple, list[tuple[object, int]]]:
        """The vertex rows, the colours (each part's colour and vertex count) and the
        texture runs of the shadow's lines, then these."""
        parts = ([] if self.shadow is None else [self.shadow]) + [self]
        blocks, colors, counts, runs = [], [], [], []
        for part in parts:
            count = 0
            for label in part.labels:
                block = label.placed()
                if not len(block):
                    continue
                blocks.append(block)
                count += len(block)
                for texture, glyphs in label.runs:
                    if runs and runs[-1][0] is texture:
                        runs[-1] = (texture, runs[-1][1] + glyphs)
                    else:
                        runs.append((texture, glyphs))
            colors.append(part.color)
            counts.append(count)
        if not blocks:
            return np.zeros((0, _FLOATS), np.float32), (), []
        return np.concatenate(blocks), (tuple(colors), tuple(counts)), runs

    def draw(self) -> None:
        """Draw the shadow's lines, then these, in the bound framebuffer."""
        if self._gl is None:
            self._gl = _TextBuffers()
        if self.dirty or (self.shadow is not None and self.shadow.dirty):
            self._gl.upload(*self._vertices())
            self.dirty = False
            if self.shadow is not None:
                self.shadow.dirty = False
        self._gl.draw()


class _TextBuffers:
    """The vertex array, buffers and runs that a `LabelLines` draws with pyglet's text
    program, in the current context."""

    def __init__(self) -> None:
        from pyglet.text.layout import get_default_layout_shader

        self.program = get_default_layout_shader()
        self.vao = VertexArray()
        self.floats = BufferObject(4)
        self.colors = BufferObject(4)
        self.indices = BufferObject(4)
        self.capacity = 0  # glyphs the index buffer holds
        self.scissor = self.program.uniforms["scissor"]["location"]
        self.runs: list[tuple[object, int]] = []
        self._colors: tuple = ()  # what the colour buffer holds (see `upload`)
        attributes = self.program.attributes
        self.vao.bind()
        self.floats.bind()
        for name, first, count in _ATTRIBUTES:
            location = attributes[name]["location"]
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, count, gl.GL_FLOAT, gl.GL_FALSE, _FLOATS * 4,
                                     first * 4)  # fmt: skip
        self.colors.bind()
        location = attributes["colors"]["location"]
        gl.glEnableVertexAttribArray(location)
        gl.glVertexAttribPointer(location, 4, gl.GL_UNSIGNED_BYTE, gl.GL_TRUE, 4, 0)
        self.indices.bind_to_index_buffer()
        self.vao.unbind()

    def upload(self, rows: np.ndarray, colors: tuple,
               runs: list[tuple[object, int]]) -> None:  # fmt: skip
        """`rows` (vertices, _FLOATS float32 each), `colors` (each part's colour and vertex
        count: its buffer is uploaded again only when they change) and the texture runs."""
        self.runs = runs
        glyphs = len(rows) // 4
        if not glyphs:
            return
        if glyphs > self.capacity:
            self.capacity = max(glyphs, 2 * self.capacity, 256)
            quads = (_QUAD[None, :] + 4 * np.arange(self.capacity, dtype=np.uint32)[:, None])
            quads = np.ascontiguousarray(quads, np.uint32)
            self.vao.bind()  # the index buffer's binding is the vertex array's
            _set_data(self.indices, quads, gl.GL_ELEMENT_ARRAY_BUFFER)
            self.vao.unbind()
        _set_data(self.floats, np.ascontiguousarray(rows, np.float32), gl.GL_ARRAY_BUFFER)
        if colors != self._colors:
            self._colors = colors
            per_vertex = np.repeat(np.array(colors[0], np.uint8), colors[1], axis=0)
            _set_data(self.colors, np.ascontiguousarray(per_vertex), gl.GL_ARRAY_BUFFER)

    def draw(self) -> None:
        if not self.runs:
            return
        # The state a Label's group sets (pyglet's TextLayoutGroup) and unsets after it;
        # every frame, so without pyglet's per-call error check (one check after).
        _USE_PROGRAM(self.program.id)
        _UNIFORM_1I(self.scissor, 0)
        _ACTIVE_TEXTURE(gl.GL_TEXTURE0)
        _ENABLE(gl.GL_BLEND)
        _BLEND_FUNC(gl.GL_SRC_ALPHA, gl.GL_ONE_MINUS_SRC_ALPHA)
        _BIND_VERTEX_ARRAY(self.vao.id)
        first = 0
        for texture, count in self.runs:
            _BIND_TEXTURE(texture.target, texture.id)
            _DRAW_ELEMENTS(gl.GL_TRIANGLES, 6 * count, gl.GL_UNSIGNED_INT, 6 * 4 * first)
            first += count
        _BIND_VERTEX_ARRAY(0)
        _DISABLE(gl.GL_BLEND)
        _USE_PROGRAM(0)
        check("drawing text")


def _set_data(buffer: BufferObject, data: np.ndarray, target: int) -> None:
    """Replace `buffer`'s store with `data` (a new size allowed)."""
    buffer.size = data.nbytes
    gl.glBindBuffer(target, buffer.id)
    gl.glBufferData(target, data.nbytes, data.ctypes.data_as(ctypes.c_void_p), buffer.usage)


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
