"""The validated scene: frozen dataclasses that everything after loading works from.

`eggscene.config.load_scene` builds these from YAML; nothing after it touches raw dicts.
One module per concept, each with its field table (`eggscene.scene.fields`) beside its
dataclass. Angles are radians, colours RGB tuples, positions world space unless said otherwise.
"""

from eggscene.options import BUTTONS, MAX_LIGHTS, NORMAL_MODES, RGB, SAMPLES, WINDOW_SIZES, Vec3
from eggscene.scene.camera import Camera
from eggscene.scene.control import Control
from eggscene.scene.light import Attenuation, Light, Orbit
from eggscene.scene.lighting import Lighting
from eggscene.scene.material import Material
from eggscene.scene.node import Node, Rotation, Spin
from eggscene.scene.output import Output
from eggscene.scene.scene import DrawItem, Scene
from eggscene.scene.shape import Shape
from eggscene.scene.shapes import SHAPES
from eggscene.scene.shapes.egg import Egg
from eggscene.scene.shapes.mesh import MeshFile
from eggscene.scene.shapes.parametric import Parametric
from eggscene.scene.shapes.teapot import Teapot
from eggscene.scene.window import Window

__all__ = [
    "BUTTONS", "MAX_LIGHTS", "NORMAL_MODES", "RGB", "SAMPLES", "SHAPES", "WINDOW_SIZES", "Vec3",
    "Attenuation", "Camera", "Control", "DrawItem", "Egg", "Lighting", "Light", "Material",
    "MeshFile", "Node", "Orbit", "Output", "Parametric", "Rotation", "Scene", "Shape", "Spin",
    "Teapot", "Window",
]
