"""The scene reader: the top level, window, lighting and materials, and what the sections
share (mouse bindings, automatic names). Camera, objects and lights have modules of their own.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from yaml.nodes import MappingNode, Node, ScalarNode

from eggscene.config import yamltree
from eggscene.config.readers import describe
from eggscene.reader.camera import CameraReader
from eggscene.reader.lights import LightReader
from eggscene.reader.objects import ObjectReader
from eggscene.scene import BUTTONS, WINDOW_SIZES, Control, Lighting, Material, Scene, Window

FIXED_FUNCTION = {
    "model": "blinn",
    "shading": "gouraud",
    "viewer": "infinite",
    "global_ambient": (0.2, 0.2, 0.2),
    "attenuate_ambient": True,
    "shininess_limit": 128.0,
}


class SceneReader(CameraReader, ObjectReader, LightReader):
    """Walks the node tree once, building the scene and collecting problems."""

    def __init__(self, file: str) -> None:
        super().__init__(file)
        self.buttons: dict[str, str] = {}  # button -> key path of its binding
        self.given_names: set[str] = set()  # the names in the list being read, for auto_name

    def bind(self, node: Node | None, path: str, button: str) -> None:
        """Record a mouse binding; a second binding of the same button is an error."""
        if button in self.buttons:
            self.error(
                node,
                path,
                f"the {button} button is already bound",
                f"by {self.buttons[button]}; one control per button",
            )
        else:
            self.buttons[button] = path

    def scene(self, root: Node | None, default_title: str, source: Path | None) -> Scene:
        if root is None:
            self.error(
                None,
                "",
                "file is empty",
                "a scene needs at least 'objects' and 'lights'; see SCENE_FORMAT.md",
            )
            return Scene(title=default_title, source=source)
        top = self.mapping(
            root, "", ("title", "window", "camera", "lighting", "materials", "objects", "lights")
        )
        if top is None:
            return Scene(title=default_title, source=source)
        title = self.text(top.get("title"), "title", default_title)
        window = self.window(top.get("window"))
        camera = self.camera(top.get("camera"))
        lighting = self.lighting(top.get("lighting"))
        materials = self.materials(top.get("materials"))
        objects = self.objects(top.get("objects"), materials)
        lights = self.lights(top.get("lights"))
        return Scene(
            title=title or default_title,
            window=window,
            camera=camera,
            lighting=lighting,
            materials=tuple(materials.values()),
            objects=objects,
            lights=lights,
            source=source,
        )

    def window(self, node: Node | None) -> Window:
        m = self.section(node, "window", ("size", "background"))
        size = self.numbers(
            m.get("size"),
            "window.size",
            2,
            (800, 800),
            low=WINDOW_SIZES[0],
            high=WINDOW_SIZES[1],
            integer=True,
        )
        background = self.rgb(m.get("background"), "window.background", (0.0, 0.0, 0.0), high=1)
        return Window(size=(int(size[0]), int(size[1])), background=background)

    def section(self, node: Node | None, path: str, keys: Sequence[str]) -> dict[str, Node]:
        if node is None or (isinstance(node, ScalarNode) and self.value(node) is None):
            return {}
        return self.mapping(node, path, keys) or {}

    def control(self, node: Node, path: str) -> Control | None:
        """A mouse binding (a light's or the camera's); its button must be free."""
        m = self.mapping(node, path, ("button", "degrees_per_pixel"))
        if m is None:
            return None
        if "button" not in m:
            self.error(node, f"{path}.button", "missing key", f"one of: {', '.join(BUTTONS)}")
            return None
        button = self.choice(m["button"], f"{path}.button", BUTTONS, "")
        dpp = self.number(
            m.get("degrees_per_pixel"), f"{path}.degrees_per_pixel", 0.5, low=-360, high=360
        )
        if dpp == 0:
            self.error(
                m["degrees_per_pixel"],
                f"{path}.degrees_per_pixel",
                "must not be 0",
                "e.g. 0.5; a negative value turns the drag around",
            )
        if not button:
            return None
        self.bind(m["button"], f"{path}.button", button)
        return Control(button, dpp)

    def lighting(self, node: Node | None) -> Lighting:
        m = self.section(
            node,
            "lighting",
            ("model", "shading", "viewer", "global_ambient", "attenuate_ambient", "preset"),
        )
        preset = None
        base = asdict(Lighting())
        if "preset" in m:
            preset = self.choice(m["preset"], "lighting.preset", ("fixed-function",), "")
            if preset:
                base.update(FIXED_FUNCTION, preset=preset)
            else:
                preset = None
        return Lighting(
            model=self.choice(m.get("model"), "lighting.model", ("phong", "blinn"), base["model"]),
            shading=self.choice(
                m.get("shading"), "lighting.shading", ("phong", "gouraud", "flat"), base["shading"]
            ),
            viewer=self.choice(
                m.get("viewer"), "lighting.viewer", ("local", "infinite"), base["viewer"]
            ),
            global_ambient=self.rgb(
                m.get("global_ambient"), "lighting.global_ambient", base["global_ambient"]
            ),
            attenuate_ambient=self.boolean(
                m.get("attenuate_ambient"), "lighting.attenuate_ambient", base["attenuate_ambient"]
            ),
            preset=preset,
            shininess_limit=base["shininess_limit"],
        )

    def materials(self, node: Node | None) -> dict[str, Material]:
        if node is None or (isinstance(node, ScalarNode) and self.value(node) is None):
            return {}
        if not isinstance(node, MappingNode):
            self.error(
                node,
                "materials",
                f"expected a mapping from names to materials, got {describe(node)}",
                "e.g. materials: {white: {diffuse: [1, 1, 1]}}",
            )
            return {}
        out: dict[str, Material] = {}
        seen: dict[str, Node] = {}
        for key, value in yamltree.mapping_items(node, self.merge_error("materials")):
            name = key.value if isinstance(key, ScalarNode) else None
            if not name:
                self.error(
                    key, "materials", "a material name must be a plain string", "e.g. white_shiny"
                )
                continue
            if name in seen:
                first = yamltree.place_of(seen[name], self.file)
                self.error(
                    key,
                    f"materials.{name}",
                    "duplicate key",
                    f"first given at line {first.line}; YAML would keep only the last",
                )
                continue
            seen[name] = key
            out[name] = self.material(value, f"materials.{name}", name)
        return out

    def material(self, node: Node, path: str, name: str | None) -> Material:
        d = Material()
        m = self.mapping(node, path, ("ambient", "diffuse", "specular", "shininess", "emission"))
        if m is None:
            return Material(name=name)
        return Material(
            ambient=self.rgb(m.get("ambient"), f"{path}.ambient", d.ambient),
            diffuse=self.rgb(m.get("diffuse"), f"{path}.diffuse", d.diffuse),
            specular=self.rgb(m.get("specular"), f"{path}.specular", d.specular),
            shininess=self.number(m.get("shininess"), f"{path}.shininess", d.shininess, low=0),
            emission=self.rgb(m.get("emission"), f"{path}.emission", d.emission),
            name=name,
        )

    def auto_name(self, prefix: str, names: dict[str, str]) -> str:
        """`prefix` and the first number that gives a name no item has or is given in the
        file: an unnamed item must not clash with a named one, before or after it."""
        n = len(names)
        while f"{prefix}{n}" in names or f"{prefix}{n}" in self.given_names:
            n += 1
        names[f"{prefix}{n}"] = "(automatic)"
        return f"{prefix}{n}"
