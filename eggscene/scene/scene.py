"""The whole scene: every section, and the draw list it gives at a time."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from eggscene.errors import Problem
from eggscene.scene.camera import Camera
from eggscene.scene.light import Light
from eggscene.scene.lighting import Lighting
from eggscene.scene.material import Material
from eggscene.scene.node import Node, Shape
from eggscene.scene.window import Window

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

    def shapes(self) -> set[Shape]:
        """The distinct shapes the scene draws (what the renderer must build)."""
        return {item.node.shape for item in self.draw_items()}
