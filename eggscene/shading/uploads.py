"""What the GPU is given: a scene's values as its float32 uniforms can hold them.

Pure numpy, no GL. The scene format allows any finite number, but a uniform is float32: a
value beyond float32's range would become inf on the cast, and inf * 0 NaN in the shader.
The renderer therefore draws `as_uploaded(scene)`, with every colour, attenuation
coefficient and shininess clipped to `FLOAT32_MAX`, and casts through `float32`; the tools
hold the GPU to the formula evaluated on the same `as_uploaded(scene)`, the inputs it really
has. (`FLOAT32_MAX` lives in `constants`, which also gives it to the shader for its own
caps.)
"""

from __future__ import annotations

import dataclasses

import numpy as np

from eggscene.scene import Light, Material, Node, Scene
from eggscene.shading import lights, materials
from eggscene.shading.constants import FLOAT32_MAX

__all__ = ["FLOAT32_MAX", "as_uploaded", "float32"]


def float32(values: object) -> np.ndarray:
    """`values` (any shape) as float32, each first clipped to +-`FLOAT32_MAX` so that a
    finite value stays finite."""
    return _clipped(values).astype(np.float32)


def as_uploaded(scene: Scene) -> Scene:
    """`scene` with the global ambient and every value of the materials' and the lights'
    uniform tables (`materials.MEMBERS`, `lights.MEMBERS`: colours, shininess, attenuation
    coefficients) clipped to +-`FLOAT32_MAX`: the values the renderer uploads. `scene`
    itself when nothing is beyond float32, so ``as_uploaded(scene) is scene`` says whether
    anything was clipped."""

    def material(m: Material) -> Material:
        return materials.uploaded(m, _clip)

    def node(n: Node) -> Node:
        children = tuple(node(c) for c in n.children)
        back = None if n.back_material is None else material(n.back_material)
        return dataclasses.replace(
            n, material=material(n.material), back_material=back, children=children
        )

    def light(li: Light) -> Light:
        # every value the lights' uniform table uploads (the position is clipped in eye space)
        return lights.uploaded(li, _clip)

    uploaded = dataclasses.replace(
        scene,
        lighting=dataclasses.replace(
            scene.lighting, global_ambient=_rgb(scene.lighting.global_ambient)
        ),
        materials=tuple(material(m) for m in scene.materials),
        objects=tuple(node(n) for n in scene.objects),
        lights=tuple(light(li) for li in scene.lights),
    )
    return scene if uploaded == scene else uploaded


def _clip(value: object) -> object:
    """A table's scene value clipped: an RGB tuple, or a number."""
    return _rgb(value) if isinstance(value, tuple) else _scalar(value)


def _clipped(values: object) -> np.ndarray:
    return np.clip(np.asarray(values, dtype=np.float64), -FLOAT32_MAX, FLOAT32_MAX)


def _rgb(values: tuple[float, ...]) -> tuple[float, ...]:
    return tuple(float(x) for x in _clipped(values))


def _scalar(value: float) -> float:
    return float(_clipped(value))
