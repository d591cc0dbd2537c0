"""What a node draws: a shape and the keys of each kind of shape (an object's `shape`)."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import Checks, Choice, Field, Number, Table
from eggscene.scene.options import NORMAL_MODES, SHAPES


@dataclass(frozen=True)
class Shape:
    """What a node draws: `kind` egg or teapot, `resolution`, `normals`, and `size` (teapot).
    Equal shapes share one mesh (the renderer's cache key)."""

    kind: str
    resolution: int
    normals: str = "analytic"
    size: float = 1.0


NORMALS = Field(
    "normals",
    Choice(NORMAL_MODES),
    "analytic: exact, outward, unit, finite everywhere, poles included; none: every vertex "
    "gets (0, 0, 1), as when glNormal is never called (the exercise's Fig. 3); faceted: one "
    "normal per triangle",
)


def _check_egg(c: Checks) -> None:
    """`resolution` must be even."""
    resolution = c.values["resolution"]
    if resolution % 2:
        c.error("resolution", f"{resolution} is odd",
                "the egg's resolution must be even so that its apex u = 1/2 is a grid line; "
                f"try {resolution + 1}")
        c.values["resolution"] = 64


EGG = Table(
    "egg",
    Shape,
    (
        Field("resolution", Number(low=4, high=2048, integer=True), "N, even: u and v are each "
              "divided into N equal steps, two triangles per grid cell", default=64),
        NORMALS,
    ),
    doc="The exercise's parametric egg, u, v in [0, 1], height 10 (y from 0 to 10). N is even "
    "so that the apex u = 1/2 is a grid line.",
    check=_check_egg,
)

TEAPOT = Table(
    "teapot",
    Shape,
    (
        Field("resolution", Number(low=2, high=256, integer=True),
              "points per Bezier patch edge, as freeglut's grid", default=8),
        Field("size", Number(low=0.0, low_open=True), "as glutSolidTeapot(size)"),
        NORMALS,
    ),
    doc="GLUT's solid teapot, as `glutSolidTeapot(size)` draws it.",
)

SHAPE_TABLES = {"egg": lambda: EGG, "teapot": lambda: TEAPOT}
assert tuple(SHAPE_TABLES) == SHAPES
