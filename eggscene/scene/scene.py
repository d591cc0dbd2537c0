"""The whole scene: every section, and the draw list it gives at a time."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING

from eggscene.errors import Problem
from eggscene.options import MAX_LIGHTS
from eggscene.scene.camera import CAMERA, Camera
from eggscene.scene.fields import Checks, Field, Items, NamedMap, Section, Table, Text
from eggscene.scene.light import LIGHT, Light
from eggscene.scene.lighting import LIGHTING, Lighting
from eggscene.scene.material import MATERIAL, Material
from eggscene.scene.node import NODE, Node
from eggscene.scene.output import OUTPUT, Output
from eggscene.scene.shape import Shape
from eggscene.scene.window import WINDOW, Window

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class DrawItem:
    """One shape to draw, with its object -> world matrix already composed."""

    node: Node
    model_matrix: np.ndarray


@dataclass(frozen=True)
class Scene:
    title: str
    window: Window = field(default_factory=Window)
    camera: Camera = field(default_factory=Camera)
    lighting: Lighting = field(default_factory=Lighting)
    output: Output = field(default_factory=Output)
    materials: tuple[Material, ...] = ()
    objects: tuple[Node, ...] = ()
    lights: tuple[Light, ...] = ()
    source: Path | None = None
    # Located warnings from loading (a colour that looks like 0-255, an angle that looks like
    # radians): the scene is valid, `check --strict` refuses it. Not part of equality.
    warnings: tuple[Problem, ...] = field(default=(), compare=False)

    @property
    def enabled_lights(self) -> tuple[Light, ...]:
        return tuple(light for light in self.lights if light.enabled)

    def draw_items(self, time: float = 0.0) -> list[DrawItem]:
        """Every node with a shape, depth first, with its world matrix at `time`."""
        import numpy as np

        items: list[DrawItem] = []

        def visit(node: Node, parent: np.ndarray) -> None:
            world = parent @ node.local_matrix(time)
            if node.shape is not None:
                items.append(DrawItem(node, world))
            for child in node.children:
                visit(child, world)

        for node in self.objects:
            visit(node, np.eye(4))
        return items

    def turn_seconds(self) -> float | None:
        """The seconds after which everything that moves (each node's spin, each light's
        orbit speed) is back where it started: 360 degrees over the greatest common divisor
        of the speeds in degrees per second (as the file writes them, to a millionth); None
        when nothing moves. An animation of exactly this long loops without a jump."""
        speeds = [abs(node.spin.speed) for node in _nodes(self.objects) if node.spin]
        for light in self.lights:
            if light.orbit is not None and light.orbit.speed is not None:
                speeds += [abs(light.orbit.speed.azimuth), abs(light.orbit.speed.elevation)]
        degrees = [Fraction(math.degrees(s)).limit_denominator(10**6) for s in speeds if s]
        if not degrees:
            return None
        common = degrees[0]
        for d in degrees[1:]:  # gcd of fractions: of the numerators over the common denominator
            lcd = common.denominator * d.denominator // math.gcd(common.denominator, d.denominator)
            common = Fraction(math.gcd(int(common * lcd), int(d * lcd)), lcd)
        return float(360 / common)

    def shapes(self) -> set[Shape]:
        """The distinct shapes the scene draws (what the renderer must build)."""
        return {item.node.shape for item in self.draw_items()}

    def files(self) -> list[str]:
        """Every file the scene reads besides its own (a `shape: mesh`'s file, the student's
        `lighting.function`), sorted: what live reload watches and no output may replace."""
        shapes = self.shapes()
        return sorted({file for s in shapes for file in s.files()} | {*self.lighting.files()})


NEEDS = "a scene needs at least 'objects' and 'lights'; see docs/scene-format.md"


def _nodes(nodes: tuple[Node, ...]) -> list[Node]:
    """Every node of the graph, children included."""
    return [n for node in nodes for n in (node, *_nodes(node.children))]


def _check(c: Checks) -> None:
    """A file with neither `objects` nor `lights` is refused, like an empty one; a scene
    with only one of them loads with a warning."""
    # A file of only a title (or only a window) shows nothing, like an empty file: an error.
    # Objects without lights, or lights without objects, are a scene still being written.
    if not c.given("objects") and not c.given("lights"):
        c.error(None, "no 'objects' and no 'lights'", NEEDS)
    elif not c.given("lights"):
        c.warn(None, "no 'lights': only emission and the global ambient light the objects",
               "add lights: [...], or write 'lights: []' to say so")
    elif not c.given("objects"):
        c.warn(None, "no 'objects': nothing is drawn",
               "add objects: [...], or write 'objects: []' to say so")


SCENE = Table(
    "scene",
    Scene,
    (
        Field("title", Text(), "the window's title and the HUD's heading (default: the file "
              "name)"),
        # before every section with colours: `input_colors` says how the walker reads them
        Field("output", Section(lambda: OUTPUT), "how the formula's colour becomes the "
              "picture's: exposure, encoding, and how the file's colours read"),
        Field("window", Section(lambda: WINDOW), "the window's size and background"),
        Field("camera", Section(lambda: CAMERA), "the camera"),
        Field("lighting", Section(lambda: LIGHTING), "how the formula is evaluated"),
        Field("materials", NamedMap(lambda: MATERIAL), "named materials for objects to use"),
        Field("objects", Items(lambda: NODE, scope="objects"), "the scene graph"),
        Field("lights", Items(lambda: LIGHT, scope="lights", max_items=MAX_LIGHTS),
              f"the lights (point, directional, spot), at most {MAX_LIGHTS}"),
    ),
    doc="A scene is one YAML file: a mapping with these keys.",
    check=_check,
)
