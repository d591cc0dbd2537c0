"""`load_scene`: YAML text -> a frozen, validated `Scene`, with every problem reported at once.

Phase one of two (see STYLE.md): this module reads the node tree from `yamltree`, checks every
key against SCENE_FORMAT.md, fills in defaults, converts degrees to radians, resolves
materials and applies the preset. It collects problems instead of stopping at the first, and
raises one `SceneError` carrying them all. Nothing after it touches raw YAML.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from eggscene import yamltree
from eggscene.errors import Problem, SceneError
from eggscene.mesh import NORMAL_MODES
from eggscene.scene import (
    BUTTONS,
    SHAPES,
    Attenuation,
    Camera,
    CameraControl,
    Control,
    Light,
    Lighting,
    Material,
    Orbit,
    Rotation,
    Scene,
    Shape,
    Spin,
    Window,
)
from eggscene.scene import Node as SceneNode
from eggscene.validate import Validator, close_match, describe, fmt

MAX_LIGHTS = 8
MAX_DEPTH = 32  # scene-graph nesting
RESOLUTION = {"egg": (4, 2048, 64), "teapot": (2, 256, 8)}  # min, max, default
FIXED_FUNCTION = {
    "model": "blinn",
    "shading": "gouraud",
    "viewer": "infinite",
    "global_ambient": (0.2, 0.2, 0.2),
    "attenuate_ambient": True,
}


def load_scene(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """Load and validate the scene file at `path`, with `--set`-style `overrides` applied.

    Raises
    ------
    SceneError
        listing every problem, each with file, line, column and key path.
    """
    path = Path(path)
    name = str(path)
    try:
        with path.open("rb") as f:  # no more than the limit: the path may be /dev/zero
            raw = f.read(yamltree.MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise SceneError([Problem(name, None, None, "", "no such file")]) from None
    except OSError as error:
        raise SceneError(
            [Problem(name, None, None, "", f"cannot read: {error.strerror}")]
        ) from None
    if len(raw) > yamltree.MAX_FILE_BYTES:
        raise SceneError(
            [
                Problem(
                    name,
                    None,
                    None,
                    "",
                    f"file is over the {yamltree.MAX_FILE_BYTES:,}-byte limit",
                    "a scene is a few kilobytes; is this the right file?",
                )
            ]
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SceneError(
            [
                Problem(
                    name, None, None, "", f"not UTF-8 text (byte {error.start})", "save it as UTF-8"
                )
            ]
        ) from None
    return load_scene_text(text, name=name, overrides=overrides, source=path)


def load_scene_text(
    text: str,
    name: str = "<string>",
    overrides: Sequence[str] = (),
    source: Path | None = None,
) -> Scene:
    """Like `load_scene`, from the YAML `text`; `name` is the file name used in messages."""
    problems: list[Problem] = []
    try:
        root = yamltree.compose(text, name)
    except yamltree.TreeError as error:
        raise SceneError([_tree_problem(error)]) from None
    for override in overrides:
        try:
            parts, value = yamltree.parse_override(override)
            root = yamltree.apply_override(root, parts, value, f"--set {override}")
        except yamltree.TreeError as error:
            problems.append(_tree_problem(error))
    default_title = Path(name).stem if source is not None else "eggscene"
    reader = _Reader(name)
    scene = reader.scene(root, default_title, source)
    problems += reader.problems
    if problems:
        labels = [f"--set {o}" for o in overrides]
        raise SceneError(sorted(problems, key=lambda p: _reading_order(p, labels)))
    return scene


def _tree_problem(error: yamltree.TreeError) -> Problem:
    p = error.place
    return Problem(p.file, p.line, p.column, "", error.message, error.hint)


def _reading_order(p: Problem, labels: list[str]) -> tuple:
    # The file's problems by line, then those of each --set in command-line order.
    where = labels.index(p.file) + 1 if p.file in labels else 0
    return (where, p.line or 0, p.column or 0)


def _radians(degrees: float) -> float:
    return math.radians(degrees)


class _Reader(Validator):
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
            m.get("size"), "window.size", 2, (800, 800), low=16, high=8192, integer=True
        )
        background = self.rgb(m.get("background"), "window.background", (0.0, 0.0, 0.0), high=1)
        return Window(size=(int(size[0]), int(size[1])), background=background)

    def section(self, node: Node | None, path: str, keys: Sequence[str]) -> dict[str, Node]:
        if node is None or (isinstance(node, ScalarNode) and self.value(node) is None):
            return {}
        return self.mapping(node, path, keys) or {}

    def camera(self, node: Node | None) -> Camera:
        d = Camera()
        m = self.section(node, "camera", ("eye", "target", "up", "fov_y", "near", "far", "control"))
        eye = self.vec3(m.get("eye"), "camera.eye", d.eye)
        target = self.vec3(m.get("target"), "camera.target", d.target)
        up = self.vec3(m.get("up"), "camera.up", d.up)
        fov = self.number(
            m.get("fov_y"), "camera.fov_y", 70.0, low=0, high=180, low_open=True, high_open=True
        )
        near = self.number(m.get("near"), "camera.near", d.near, low=0, low_open=True)
        far = self.number(m.get("far"), "camera.far", d.far, low=0, low_open=True)
        if far <= near:
            given = "far" if "far" in m else "near"  # near alone can pass the default far
            self.error(
                m[given],
                f"camera.{given}",
                f"far ({fmt(far)}) must be greater than near ({fmt(near)})",
                None if "far" in m else f"far is {fmt(far)} unless given; give a larger far",
            )
        view = tuple(e - t for e, t in zip(eye, target, strict=True))
        if all(c == 0 for c in view):
            self.error(m.get("eye") or node, "camera.eye", "eye and target are the same point")
        else:
            cross = _cross(view, up)
            if _norm(cross) <= 1e-9 * _norm(view) * max(_norm(up), 1e-300):
                self.error(
                    m.get("up") or node,
                    "camera.up",
                    "up is parallel to the view direction (eye - target)",
                    "choose an up vector across the line of sight, e.g. [0, 1, 0]",
                )
        control = None
        if "control" in m:
            c = self.control(m["control"], "camera.control")
            if c is not None:
                control = CameraControl(*c)
        return Camera(
            eye=eye, target=target, up=up, fov_y=_radians(fov), near=near, far=far, control=control
        )

    def control(self, node: Node, path: str) -> tuple[str, float] | None:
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
            self.error(m["degrees_per_pixel"], f"{path}.degrees_per_pixel", "must not be 0")
        if not button:
            return None
        self.bind(m["button"], f"{path}.button", button)
        return button, dpp

    def lighting(self, node: Node | None) -> Lighting:
        m = self.section(
            node,
            "lighting",
            ("model", "shading", "viewer", "global_ambient", "attenuate_ambient", "preset"),
        )
        preset = None
        base = dict(Lighting().__dict__)
        if "preset" in m:
            preset = self.choice(m["preset"], "lighting.preset", ("fixed-function",), "")
            if preset:
                base.update(FIXED_FUNCTION, preset=preset, shininess_limit=128.0)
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
            )
            return {}
        out: dict[str, Material] = {}
        seen: dict[str, Node] = {}
        for key, value in yamltree.mapping_items(node):
            name = key.value if isinstance(key, ScalarNode) else None
            if not name:
                self.error(key, "materials", "a material name must be a plain string")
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

    def objects(self, node: Node | None, materials: dict[str, Material]) -> tuple[SceneNode, ...]:
        names: dict[str, str] = {}
        self.given_names = _given_names(node, nested="children")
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
            self.error(node, path, f"objects nest deeper than {MAX_DEPTH} levels")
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
            self.error(node, path, f"expected a material name or a mapping, got {describe(node)}")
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
            angle=_radians(self.number(m.get("angle"), f"{path}.angle", 0.0)),
        )

    def spin(self, node: Node | None, path: str) -> Spin | None:
        if node is None:
            return None
        m = self.section(node, path, ("axis", "speed"))
        return Spin(
            axis=self.axis(m.get("axis"), f"{path}.axis", (0.0, 1.0, 0.0)),
            speed=_radians(self.number(m.get("speed"), f"{path}.speed", 0.0)),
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

    def lights(self, node: Node | None) -> tuple[Light, ...]:
        entries = self.items(node, "lights")
        if len(entries) > MAX_LIGHTS:
            self.error(
                node,
                "lights",
                f"{len(entries)} lights, at most {MAX_LIGHTS}",
                "OpenGL 1.x has eight lights; so does eggscene",
            )
        names: dict[str, str] = {}
        self.given_names = _given_names(node)
        out = []
        for path, item in entries:
            light = self.light(item, path, names)
            if light is not None:
                out.append(light)
        return tuple(out)

    def light(self, node: Node, path: str, names: dict[str, str]) -> Light | None:
        m = self.mapping(node, path, self.LIGHT_KEYS)
        if m is None:
            return None
        name = self.text(m.get("name"), f"{path}.name", None)
        if name is None:
            name = self.auto_name("light", names)
        else:
            self.unique(names, name, m["name"], f"{path}.name", "light")
        white = (1.0, 1.0, 1.0)
        color = self.rgb(m.get("color"), f"{path}.color", white)
        if "color" in m:
            for key in ("diffuse", "specular"):
                if key in m:
                    self.error(
                        m[key],
                        f"{path}.{key}",
                        f"give either color or {key}, not both",
                        "color sets diffuse and specular together",
                    )
        diffuse = self.rgb(m.get("diffuse"), f"{path}.diffuse", color)
        specular = self.rgb(m.get("specular"), f"{path}.specular", color)
        ambient = self.rgb(m.get("ambient"), f"{path}.ambient", (0.0, 0.0, 0.0))
        attenuation = self.attenuation(m.get("attenuation"), f"{path}.attenuation")
        enabled = self.boolean(m.get("enabled"), f"{path}.enabled", True)

        position: tuple | None = None
        orbit = None
        if "position" in m and "orbit" in m:
            self.error(
                m["orbit"],
                f"{path}.orbit",
                "give either position or orbit, not both",
                "position fixes the light; orbit puts it on a sphere",
            )
        if "orbit" in m:
            orbit = self.orbit(m["orbit"], f"{path}.orbit")
        else:
            position = self.vec3(m.get("position"), f"{path}.position", (0.0, 0.0, 10.0))
        control = None
        if "control" in m:
            if orbit is None and "orbit" not in m:
                self.error(
                    m["control"],
                    f"{path}.control",
                    "only an orbit light can be controlled",
                    "replace position with orbit: {radius, azimuth, elevation}",
                )
            else:
                c = self.control(m["control"], f"{path}.control")
                if c is not None:
                    control = Control(*c)
        return Light(
            name=name,
            diffuse=diffuse,
            specular=specular,
            ambient=ambient,
            attenuation=attenuation,
            enabled=enabled,
            position=position,
            orbit=orbit,
            control=control,
        )

    def attenuation(self, node: Node | None, path: str) -> Attenuation:
        m = self.section(node, path, ("constant", "linear", "quadratic"))
        if not m:
            return Attenuation()
        a = Attenuation(
            constant=self.number(m.get("constant"), f"{path}.constant", 1.0, low=0),
            linear=self.number(m.get("linear"), f"{path}.linear", 0.0, low=0),
            quadratic=self.number(m.get("quadratic"), f"{path}.quadratic", 0.0, low=0),
        )
        if a.constant == a.linear == a.quadratic == 0:
            self.error(
                node,
                path,
                "constant, linear and quadratic are all 0",
                "the light would be infinitely bright; use constant: 1",
            )
            return Attenuation()
        return a

    def orbit(self, node: Node, path: str) -> Orbit | None:
        m = self.mapping(node, path, ("radius", "azimuth", "elevation", "center"))
        if m is None:
            return None
        return Orbit(
            radius=self.number(m.get("radius"), f"{path}.radius", 10.0, low=0, low_open=True),
            azimuth=_radians(self.number(m.get("azimuth"), f"{path}.azimuth", 0.0)),
            elevation=_radians(self.number(m.get("elevation"), f"{path}.elevation", 0.0)),
            center=self.vec3(m.get("center"), f"{path}.center", (0.0, 0.0, 0.0)),
        )


def _given_names(node: Node | None, nested: str | None = None) -> set[str]:
    """Every `name` the file gives the items of the list `node` (and, with `nested`, of the
    lists under that key, at any depth)."""
    names: set[str] = set()
    stack = [node]
    while stack:
        items = stack.pop()
        if not isinstance(items, SequenceNode):
            continue
        for item in items.value:
            if not isinstance(item, MappingNode):
                continue
            for key, value in yamltree.mapping_items(item):
                if key.value == "name" and isinstance(value, ScalarNode):
                    names.add(value.value)
                elif nested is not None and key.value == nested:
                    stack.append(value)
    return names


def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a: tuple) -> float:
    return math.sqrt(sum(c * c for c in a))
