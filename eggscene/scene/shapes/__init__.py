"""The registry of shapes: each kind's table, in the order the format's reference lists them.

A kind is one module here: its frozen dataclass (a `eggscene.scene.shape.Shape`: the mesh it
builds, its vertex count, its coarse stand-in for bounds, whether `+` / `-` resize it) and
its field table, from which the walker reads it and the reference and the schema document
it. A new kind is that module and a line below.
"""

from __future__ import annotations

from collections.abc import Callable

from eggscene.scene.fields import Table
from eggscene.scene.shapes.egg import EGG
from eggscene.scene.shapes.mesh import MESH
from eggscene.scene.shapes.parametric import PARAMETRIC
from eggscene.scene.shapes.teapot import TEAPOT

TABLES: tuple[Table, ...] = (EGG, TEAPOT, PARAMETRIC, MESH)

SHAPES = tuple(table.name for table in TABLES)
"""The kinds' names, as a file writes them (`shape: egg`)."""
SHAPE_TABLES: dict[str, Callable[[], Table]] = {t.name: (lambda t=t: t) for t in TABLES}
"""name -> its table, as an object's `shape` field (a `Variant`) takes them."""
