"""The validated scene: frozen dataclasses that everything after loading works from.

`eggscene.loader.load_scene` builds these from YAML; nothing after it touches raw dicts.
Angles are radians, colours RGB tuples, positions world space unless said otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

# numpy (and the matrix code) only where a method needs it: `eggscene check` validates a
# file with none of it, which saves a cold start about a third of its time.
if TYPE_CHECKING:
    import numpy as np

Vec3 = tuple[float, float, float]
RGB = tuple[float, float, float]

BUTTONS = ("left", "middle", "right")
WINDOW_SIZES = (16, 8192)  # pixels, each side
MAX_LIGHTS = 8  # as OpenGL 1.x guarantees; the loader, the program and the reference obey it
SHAPES = ("egg", "teapot")
NORMAL_MODES = ("analytic", "none", "faceted")  # an object's `normals`


@dataclass(frozen=True)
class Material:
    """Phong coefficients: ka, kd, ks (RGB, >= 0), the shininess n and an emission ke."""

    ambient: RGB = (0.2, 0.2, 0.2)
    diffuse: RGB = (0.8, 0.8, 0.8)
    specular: RGB = (0.0, 0.0, 0.0)
    shininess: float = 0.0
    emission: RGB = (0.0, 0.0, 0.0)
    name: str | None = None

    @property
    def has_specular(self) -> bool:
        return any(c > 0 for c in self.specular)

    @property
    def has_emission(self) -> bool:
        return any(c > 0 for c in self.emission)


@dataclass(frozen=True)
class Attenuation:
    """att = 1 / (constant + linear d + quadratic d^2), d the light-to-point distance."""

    constant: float = 1.0
    linear: float = 0.0
    quadratic: float = 0.0

    @property
    def is_none(self) -> bool:
        return (self.constant, self.linear, self.quadratic) == (1.0, 0.0, 0.0)

    def factor(self, d: np.ndarray | float) -> np.ndarray | float:
        return 1.0 / (self.constant + self.linear * d + self.quadratic * d * d)


@dataclass(frozen=True)
class Control:
    """A mouse button bound to an orbit controller (a light's or the camera's)."""

    button: str
    degrees_per_pixel: float = 0.5


@dataclass(frozen=True)
class Orbit:
    """A point on a sphere: radius > 0, azimuth and elevation in radians, around `center`."""

    radius: float
    azimuth: float = 0.0
    elevation: float = 0.0
    center: Vec3 = (0.0, 0.0, 0.0)

    def position(self) -> np.ndarray:
        from eggscene.orbit import orbit_position

        return orbit_position(self.radius, self.azimuth, self.elevation, self.center)


@dataclass(frozen=True)
class Light:
    """A point light. Exactly one of `position` (fixed, world space) and `orbit` is set."""

    name: str
    diffuse: RGB = (1.0, 1.0, 1.0)
    specular: RGB = (1.0, 1.0, 1.0)
    ambient: RGB = (0.0, 0.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation)
    enabled: bool = True
    position: Vec3 | None = (0.0, 0.0, 10.0)
    orbit: Orbit | None = None
    control: Control | None = None

    def world_position(self) -> np.ndarray:
        """(3,) float64, world space."""
        import numpy as np

        if self.orbit is not None:
            return self.orbit.position()
        return np.asarray(self.position, dtype=np.float64)


@dataclass(frozen=True)
class Camera:
    eye: Vec3 = (0.0, 0.0, 20.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = math.radians(70.0)
    near: float = 1.0
    far: float = 100.0
    control: Control | None = None

    def view_matrix(self) -> np.ndarray:
        """World -> eye space."""
        from eggscene import transform

        return transform.look_at(self.eye, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Eye -> clip space for a viewport of width / height = `aspect`."""
        from eggscene import transform

        return transform.perspective(self.fov_y, aspect, self.near, self.far)


@dataclass(frozen=True)
class Lighting:
    """How the formula is evaluated; `shininess_limit` is 128 under the fixed-function preset."""

    model: str = "phong"  # phong: (R.V)^n; blinn: (N.H)^n
    shading: str = "phong"  # phong: per fragment; gouraud: per vertex; flat: once per triangle
    viewer: str = "local"  # local: V towards the eye; infinite: V = view axis
    global_ambient: RGB = (0.0, 0.0, 0.0)
    attenuate_ambient: bool = False
    preset: str | None = None
    shininess_limit: float | None = None

    def shininess(self, material: Material) -> float:
        if self.shininess_limit is None:
            return material.shininess
        return min(material.shininess, self.shininess_limit)


@dataclass(frozen=True)
class Rotation:
    axis: Vec3 = (0.0, 1.0, 0.0)
    angle: float = 0.0  # radians


@dataclass(frozen=True)
class Spin:
    axis: Vec3 = (0.0, 1.0, 0.0)
    speed: float = 0.0  # radians per second


@dataclass(frozen=True)
class Shape:
    """What a node draws: `kind` egg or teapot, `resolution`, `normals`, and `size` (teapot)."""

    kind: str
    resolution: int
    normals: str = "analytic"
    size: float = 1.0


@dataclass(frozen=True)
class Node:
    """A scene-graph node; its transform is T(position) R(rotation) R(spin t) S(scale)."""

    name: str
    shape: Shape | None = None
    material: Material = field(default_factory=Material)
    position: Vec3 = (0.0, 0.0, 0.0)
    rotation: Rotation = field(default_factory=Rotation)
    scale: Vec3 = (1.0, 1.0, 1.0)
    spin: Spin | None = None
    children: tuple[Node, ...] = ()

    def local_matrix(self, time: float = 0.0) -> np.ndarray:
        """Object -> parent space at animation time `time` seconds."""
        from eggscene import transform

        m = transform.translate(self.position) @ transform.rotate(
            self.rotation.axis, self.rotation.angle
        )
        if self.spin is not None:
            m = m @ transform.rotate(self.spin.axis, self.spin.speed * time)
        return m @ transform.scale(self.scale)


@dataclass(frozen=True)
class Window:
    size: tuple[int, int] = (800, 800)
    background: RGB = (0.0, 0.0, 0.0)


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
