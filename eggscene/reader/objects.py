"""Reading the `objects` section: the scene graph of shapes (SCENE_FORMAT.md, objects)."""

from __future__ import annotations

import math

from yaml.nodes import MappingNode, Node, SequenceNode

from eggscene.config.readers import Validator, close_match, describe, given_names
from eggscene.scene import NORMAL_MODES, SHAPES, Material, Rotation, Shape, Spin
from eggscene.scene import Node as SceneNode

MAX_DEPTH = 32  # scene-graph nesting
RESOLUTION = {"egg": (4, 2048, 64), "teapot": (2, 256, 8)}  # min, max, default


class ObjectReader(Validator):
    """Nodes with their shapes, materials and transforms; names unique across the graph."""

    def objects(self, node: Node | None, materials: dict[str, Material]) -> tuple[SceneNode, ...]:
        names: dict[str, str] = {}
        self.given_names = given_names(node, nested="children")
        return tuple(
            n
            for path, item in self.items(node, "objects")
            if (n := self.node(item, path, materials, names, 0)) is not None
        )

    NODE_KEYS = (
        "name",
        "shape",
        "material",
        "position",
        "rotation",
        "scale",
        "spin",
        "children",
        "resolution",
        "normals",
        "size",
    )

    def node(
        self,
        node: Node,
        path: str,
        materials: dict[str, Material],
        names: dict[str, str],
        depth: int,
    ) -> SceneNode | None:
        if depth > MAX_DEPTH:
            self.error(
                node,
                path,
                f"objects nest deeper than {MAX_DEPTH} levels",
                "move some children up a level",
            )
            return None
        m = self.mapping(node, path, self.NODE_KEYS)
        if m is None:
            return None
        shape_kind = self.choice(m.get("shape"), f"{path}.shape", SHAPES, "") or None
        name = self.text(m.get("name"), f"{path}.name", None)
        if name is None:
            name = self.auto_name(shape_kind or "group", names)
        else:
            self.unique(names, name, m["name"], f"{path}.name", "object")

        shape = None
        if shape_kind is not None:
            shape = self.shape(shape_kind, m, path)
        elif "shape" not in m:
            for key in ("resolution", "normals", "size", "material"):
                if key in m:
                    self.error(
                        m[key],
                        f"{path}.{key}",
                        "only a node with a shape takes this key",
                        "add 'shape: egg' or 'shape: teapot', or move it to a child",
                    )

        material = Material()
        if "material" in m:
            material = self.material_ref(m["material"], f"{path}.material", materials)
        scale_node = m.get("scale")
        scale = (1.0, 1.0, 1.0)
        if scale_node is not None:
            if isinstance(scale_node, SequenceNode):
                scale = self.vec3(scale_node, f"{path}.scale", scale)
            else:
                s = self.number(scale_node, f"{path}.scale", 1.0)
                scale = (s, s, s)
            if any(c == 0 for c in scale):
                self.error(
                    scale_node,
                    f"{path}.scale",
                    "a scale must not be zero",
                    "a zero scale flattens the object and breaks its normals",
                )
                scale = (1.0, 1.0, 1.0)
        children = tuple(
            c
            for cpath, item in self.items(m.get("children"), f"{path}.children")
            if (c := self.node(item, cpath, materials, names, depth + 1)) is not None
        )
        return SceneNode(
            name=name,
            shape=shape,
            material=material,
            position=self.vec3(m.get("position"), f"{path}.position", (0.0, 0.0, 0.0)),
            rotation=self.rotation(m.get("rotation"), f"{path}.rotation"),
            scale=scale,
            spin=self.spin(m.get("spin"), f"{path}.spin"),
            children=children,
        )

    def shape(self, kind: str, m: dict[str, Node], path: str) -> Shape:
        low, high, default = RESOLUTION[kind]
        resolution = int(
            self.number(
                m.get("resolution"), f"{path}.resolution", default, low=low, high=high, integer=True
            )
        )
        if kind == "egg" and resolution % 2:
            self.error(
                m["resolution"],
                f"{path}.resolution",
                f"{resolution} is odd",
                "the egg's resolution must be even so that its apex u = 1/2 is a grid "
                f"line; try {resolution + 1}",
            )
            resolution = default
        size = 1.0
        if "size" in m:
            if kind == "teapot":
                size = self.number(m["size"], f"{path}.size", 1.0, low=0, low_open=True)
            else:
                self.error(
                    m["size"],
                    f"{path}.size",
                    f"{kind} takes no size",
                    "size is the teapot's; use scale",
                )
        normals = self.choice(m.get("normals"), f"{path}.normals", NORMAL_MODES, "analytic")
        return Shape(kind=kind, resolution=resolution, normals=normals, size=size)

    def material_ref(self, node: Node, path: str, materials: dict[str, Material]) -> Material:
        if isinstance(node, MappingNode):
            return self.material(node, path, None)
        name = self.value(node)
        if not isinstance(name, str):
            self.error(
                node,
                path,
                f"expected a material name or a mapping, got {describe(node)}",
                "a name from materials, or e.g. {diffuse: [1, 1, 1]}",
            )
            return Material()
        if name not in materials:
            hint = close_match(name, list(materials)) or (
                f"defined: {', '.join(materials)}" if materials else "no materials are defined"
            )
            self.error(node, path, f"unknown material {name!r}", hint)
            return Material()
        return materials[name]

    def rotation(self, node: Node | None, path: str) -> Rotation:
        m = self.section(node, path, ("axis", "angle"))
        return Rotation(
            axis=self.axis(m.get("axis"), f"{path}.axis", (0.0, 1.0, 0.0)),
            angle=math.radians(self.number(m.get("angle"), f"{path}.angle", 0.0)),
        )

    def spin(self, node: Node | None, path: str) -> Spin | None:
        if node is None:
            return None
        m = self.section(node, path, ("axis", "speed"))
        return Spin(
            axis=self.axis(m.get("axis"), f"{path}.axis", (0.0, 1.0, 0.0)),
            speed=math.radians(self.number(m.get("speed"), f"{path}.speed", 0.0)),
        )

    LIGHT_KEYS = (
        "name",
        "color",
        "diffuse",
        "specular",
        "ambient",
        "attenuation",
        "enabled",
        "position",
        "orbit",
        "control",
    )
