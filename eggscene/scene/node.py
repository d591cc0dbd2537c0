"""Scene-graph nodes: shapes with their materials and transforms (the `objects` section)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eggscene.options import Vec3
from eggscene.scene.fields import (
    AXIS,
    DEGREES,
    Checks,
    Field,
    Items,
    Number,
    Reference,
    Scale,
    Section,
    Table,
    Text,
    Variant,
    Vector,
)
from eggscene.scene.material import MATERIAL, Material
from eggscene.scene.shape import EXTENT_LIMIT, Shape
from eggscene.scene.shapes import SHAPE_TABLES
from eggscene.scene.shapes.egg import CENTRED, Egg

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Rotation:
    axis: Vec3 = (0.0, 1.0, 0.0)
    angle: float = 0.0  # radians


@dataclass(frozen=True)
class Spin:
    axis: Vec3 = (0.0, 1.0, 0.0)
    speed: float = 0.0  # radians per second


@dataclass(frozen=True)
class Node:
    """A scene-graph node; its transform is T(position) R(rotation) R(spin t) S(scale)."""

    name: str
    shape: Shape | None = None
    material: Material = field(default_factory=Material)
    back_material: Material | None = None  # with lighting.two_sided; None: `material`
    position: Vec3 = (0.0, 0.0, 0.0)
    rotation: Rotation = field(default_factory=Rotation)
    scale: Vec3 = (1.0, 1.0, 1.0)
    spin: Spin | None = None
    children: tuple[Node, ...] = ()

    def local_matrix(self, time: float = 0.0) -> np.ndarray:
        """Object -> parent space at animation time `time` seconds."""
        from eggscene.geometry import transform

        m = transform.translate(self.position) @ transform.rotate(
            self.rotation.axis, self.rotation.angle
        )
        if self.spin is not None:
            m = m @ transform.rotate(self.spin.axis, transform.angle_at(self.spin.speed, time))
        return m @ transform.scale(self.scale)


ROTATION = Table(
    "rotation",
    Rotation,
    (
        Field("axis", AXIS, "the axis, object space; not zero"),
        Field("angle", DEGREES, "counter-clockwise looking down the axis"),
    ),
    doc="A fixed rotation about an axis through the node's origin.",
)

SPIN = Table(
    "spin",
    Spin,
    (
        Field("axis", AXIS, "the axis it spins about; not zero"),
        Field("speed", Number(unit="degrees per second"), "the animation's angular speed"),
    ),
    doc="An animation: at time t the node is turned by speed * t about the axis, after its "
    "rotation (the window's Space pauses it, `eggscene render --time` picks t).",
)

MAX_DEPTH = 32  # scene-graph nesting


def _check_node(c: Checks) -> None:
    """`material`, `back_material`, `resolution`, `normals` and `size` only on a node with a
    `shape`, and only the shape's own keys (`size` is the teapot's). A `back_material` without
    `lighting.two_sided` is never seen (a warning). Names are unique in the whole scene graph,
    children included; an unnamed node is called after its shape and a number."""
    for key in ("material", "back_material"):
        if not c.given("shape") and c.given(key):
            c.error(key, "only a node with a shape takes this key",
                    "add 'shape: egg' or 'shape: teapot', or move it to a child")
    scale = c.values.get("scale")
    if c.given("scale") and scale is not None and not all(
            1 / EXTENT_LIMIT <= abs(x) <= EXTENT_LIMIT for x in scale):
        c.error("scale", f"a scale of {', '.join(f'{x:g}' for x in scale)} is out of range",
                "each must be 1e-30 <= |s| <= 1e30: the GPU's float32 matrices and their "
                "inverse (for the normals) hold no more")
    if not c.given("position") and isinstance(c.values.get("shape"), Egg):
        c.values["position"] = CENTRED  # a bare egg is centred, as the seed scenes place it
    lighting = c.section("lighting")
    if c.given("back_material") and not (lighting is not None and lighting.two_sided):
        c.warn("back_material", "back_material is used only with lighting.two_sided",
               "add lighting: {two_sided: true}, or remove it")


NODE = Table(
    "object",
    Node,
    (
        Field("name", Text(), "unique in the scene graph; `--set objects.NAME.KEY=...` "
              "reaches it"),
        Field("shape", Variant(SHAPE_TABLES), "what it draws; none: a group of its children"),
        Field("material", Reference("materials", lambda: MATERIAL),
              "a name from materials, or a material inline"),
        Field("back_material", Reference("materials", lambda: MATERIAL),
              "the back faces' material with lighting.two_sided (GL_BACK); default: "
              "material"),
        Field("position", Vector(3, Number(low=-EXTENT_LIMIT, high=EXTENT_LIMIT)),
              "translation, parent space; within +-1e30, as float32 matrices can hold. An "
              "egg's default is [0, -5, 0], which centres it at the origin (its formula spans "
              "y 0..10), where the lights' orbits are; every other node's is [0, 0, 0]"),
        Field("rotation", Section(lambda: ROTATION), "a fixed rotation"),
        Field("scale", Scale(), "a number, or [x, y, z]; none zero (negative mirrors); each "
              "1e-30 <= |s| <= 1e30, as float32 matrices (and their inverse) can hold"),
        Field("spin", Section(lambda: SPIN), "a rotation that turns with time"),
        Field("children", Items(lambda: NODE, scope="objects", max_depth=MAX_DEPTH),
              "nodes whose transforms compose with this one's"),
    ),
    doc="A scene-graph node; its transform is T(position) R(rotation) R(spin t) S(scale), "
    "composed with its parent's. A node without `shape` only groups its children.",
    check=_check_node,
    auto_name=lambda values: values["shape"].kind if values["shape"] is not None else "group",
)
