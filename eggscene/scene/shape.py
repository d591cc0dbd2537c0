"""What a node draws: the base of every kind of shape (an object's `shape`), and what the kinds
share. Each kind is a module of `eggscene.scene.shapes`, and its registry is that package."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from eggscene.options import NORMAL_MODES
from eggscene.scene.fields import Choice, Field, Number, Table

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh

# The largest scale, offset or size a node or shape may have, and 1 / the smallest scale: the
# GPU's matrices and vertices are float32 (largest 3.4e38), and beyond this a scene would
# reach inf or NaN there (a vertex of 1e39, the inverse of a scale of 1e-39).
EXTENT_LIMIT = 1e30


@dataclass(frozen=True)
class Shape(ABC):
    """What a node draws: one frozen dataclass per kind (`kind`, the name a file gives it),
    with that kind's keys as its attributes. Equal shapes share one mesh (the renderer's cache
    key), so every attribute is hashable: strings, numbers and tuples."""

    kind: ClassVar[str]
    resizable: ClassVar[bool] = False
    """Whether the window's `+` / `-` double and halve its `resolution`: a `Resizable`."""

    @abstractmethod
    def vertex_count(self) -> int:
        """The vertices `build` gives, at most, from the fields alone (no numpy: `check`
        budgets the scene's meshes with it, `eggscene.config.budget`)."""

    @abstractmethod
    def build(self, dtype: type) -> Mesh:
        """The mesh in object space, positions and normals in `dtype` (numpy is imported
        here, not where the shape is read)."""

    def files(self) -> tuple[str, ...]:
        """The files it is built from, which live reload watches as it watches the scene's."""
        return ()

    def coarse(self) -> Shape:
        """A shape whose mesh bounds this one's closely and is quick to build (the scene's
        bounding sphere, `eggscene.geometry.bounds`): itself, unless the kind says better."""
        return self



@dataclass(frozen=True)
class Resizable(Shape):
    """A kind the window's `+` / `-` resize: its `resolution` doubled and halved within the
    limits of its table."""

    resizable: ClassVar[bool] = True
    resolution: int

    @abstractmethod
    def resized(self, steps: int) -> Resizable:
        """This shape at its resolution times 2 ** `steps`, within its limits."""

    @abstractmethod
    def resolution_limits(self) -> tuple[int, int]:
        """(lowest, highest) resolution its table allows."""


def limits(table: Table, key: str) -> tuple[int, int]:
    """(low, high) of the integer field `key` of `table`."""
    kind = table.field(key).kind
    assert isinstance(kind, Number)
    return int(kind.low), int(kind.high)


def scaled(resolution: int, steps: int, low: int, high: int, multiple: int = 1) -> int:
    """`resolution` times 2 ** `steps`, rounded to a `multiple`, within low..high."""
    scaled = multiple * round(round(resolution * 2.0**steps) / multiple)
    return int(min(max(scaled, low), high))


NORMALS = Field(
    "normals",
    Choice(NORMAL_MODES),
    "analytic: exact, outward, unit, finite everywhere, poles included; none: every vertex "
    "gets (0, 0, 1), as when glNormal is never called (the exercise's Fig. 3); faceted: one "
    "normal per triangle",
)
