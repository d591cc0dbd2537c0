"""`shape: teapot`: GLUT's solid teapot (`eggscene.geometry.teapot`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from eggscene.scene.fields import Field, Number, Table
from eggscene.scene.shape import EXTENT_LIMIT, NORMALS, Resizable, limits, scaled

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh


@dataclass(frozen=True)
class Teapot(Resizable):
    """glutSolidTeapot(`size`) with `resolution` points per Bezier patch edge, `normals`
    analytic, none or faceted."""

    kind: ClassVar[str] = "teapot"
    resolution: int = 8
    normals: str = "analytic"
    size: float = 1.0

    def vertex_count(self) -> int:
        """At most: the 32 patches' R x R points before welding; three a triangle (two a grid
        cell) faceted, before the collapsed corners' triangles are dropped."""
        r = self.resolution
        return 3 * 64 * (r - 1) ** 2 if self.normals == "faceted" else 32 * r * r

    def build(self, dtype: type) -> Mesh:
        from eggscene.geometry import teapot

        return teapot.mesh(self.resolution, size=self.size, normals=self.normals, dtype=dtype)

    def coarse(self) -> Teapot:
        return Teapot(3, "none", self.size)

    def resized(self, steps: int) -> Teapot:
        resolution = scaled(self.resolution, steps, *self.resolution_limits())
        return Teapot(resolution, self.normals, self.size)

    def resolution_limits(self) -> tuple[int, int]:
        return limits(TEAPOT, "resolution")


TEAPOT = Table(
    Teapot.kind,
    Teapot,
    (
        Field("resolution", Number(low=2, high=256, integer=True),
              "points per Bezier patch edge, as freeglut's grid"),
        Field("size", Number(low=0.0, high=EXTENT_LIMIT, low_open=True),
              "as glutSolidTeapot(size); at most 1e30, so that its float32 vertices stay "
              "finite"),
        NORMALS,
    ),
    doc="GLUT's solid teapot, as `glutSolidTeapot(size)` draws it.",
)
