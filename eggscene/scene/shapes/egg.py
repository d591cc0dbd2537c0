"""`shape: egg`: the exercise's parametric egg (`eggscene.geometry.egg`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from eggscene.scene.fields import Checks, Field, Number, Table
from eggscene.scene.shape import NORMALS, Resizable, limits, scaled

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh


CENTRED = (0.0, -5.0, 0.0)
"""An egg node's position when the file gives none: the exercise's formula spans y 0..10
(x and z +-4.4 around the y axis), so this puts its middle at the origin, where the camera
looks and the lights' orbits are centred by default."""


@dataclass(frozen=True)
class Egg(Resizable):
    """The egg at `resolution` N (even) steps of u and v, with `normals` analytic, none or
    faceted."""

    kind: ClassVar[str] = "egg"
    resolution: int = 64
    normals: str = "analytic"

    def vertex_count(self) -> int:
        """Exact: the grid's (N - 1) N + 2 (the poles welded), three a triangle faceted."""
        n = self.resolution
        return 3 * (2 * n * n - 4 * n) if self.normals == "faceted" else n * n - 2 * n + 2

    def build(self, dtype: type) -> Mesh:
        from eggscene.geometry import egg

        return egg.mesh(self.resolution, normals=self.normals, dtype=dtype)

    def coarse(self) -> Egg:
        return Egg(8, "none")

    def resized(self, steps: int) -> Egg:
        # even, so that the apex stays a grid line
        resolution = scaled(self.resolution, steps, *self.resolution_limits(), multiple=2)
        return Egg(resolution, self.normals)

    def resolution_limits(self) -> tuple[int, int]:
        return limits(EGG, "resolution")


def _check_egg(c: Checks) -> None:
    """`resolution` must be even."""
    resolution = c.values["resolution"]
    if resolution % 2:
        c.error("resolution", f"{resolution} is odd",
                "the egg's resolution must be even so that its apex u = 1/2 is a grid line; "
                f"try {resolution + 1}")
        c.values["resolution"] = Egg.resolution


EGG = Table(
    Egg.kind,
    Egg,
    (
        Field("resolution", Number(low=4, high=2048, integer=True), "N, even: u and v are each "
              "divided into N equal steps, two triangles per grid cell"),
        NORMALS,
    ),
    doc="The exercise's parametric egg, u, v in [0, 1], height 10 (y from 0 to 10). N is even "
    "so that the apex u = 1/2 is a grid line.",
    check=_check_egg,
    schema_rules=(("an even resolution", {"properties": {"resolution": {"multipleOf": 2}}}),),
)
