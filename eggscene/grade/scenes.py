"""The grader's diagnostic scenes: one light each, on the egg, close enough and coloured so
that each mistake of `grade.mistakes` shows by 16 levels or more on a visible area (a light
low over the side, so that the egg has both sides of N.L in view; every colour distinct per
channel, so that a swapped colour shows; a strong attenuation; a narrow spot with an
exponent and its own ambient). tests/gl/test_grade_corpus.py measures that they do."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from eggscene.config.loader import load_scene_text
from eggscene.scene import Scene

SIZE = (128, 128)

_COMMON = """
window: {size: [128, 128], background: [0, 0, 0]}
camera: {eye: [0, 0, 16], target: [0, 0, 0], fov_y: 50}
lighting: {model: %(model)s, global_ambient: [0, 0, 0]}
materials:
  clay: {ambient: [0.6, 0.9, 0.3], diffuse: [0.8, 0.45, 0.6], specular: [0.7, 0.6, 0.35],
         shininess: %(shininess)s}
objects:
  - {name: egg, shape: egg, resolution: 96, material: clay, position: [0, -5, 0]}
"""

LIGHTS = {
    "point": """
lights:
  - {name: lamp, type: point, position: [7, 3, 4], ambient: [0.25, 0.12, 0.4],
     diffuse: [0.9, 0.7, 0.5], specular: [0.5, 0.8, 1.0],
     attenuation: {constant: 0.4, linear: 0.08, quadratic: 0.012}}
""",
    "directional": """
lights:
  - {name: sky, type: directional, direction: [-1, -0.4, -0.5], ambient: [0.3, 0.2, 0.1],
     diffuse: [0.5, 0.8, 0.9], specular: [1.0, 0.7, 0.4]}
""",
    "spot": """
lights:
  - {name: spot, type: spot, position: [4, 2, 9], ambient: [0.4, 0.3, 0.2],
     diffuse: [0.9, 0.9, 0.6], specular: [0.8, 1.0, 0.7],
     attenuation: {constant: 0.5, linear: 0.02, quadratic: 0.002},
     spot: {target: [0, 0, 0], cutoff: 25, exponent: 6}}
""",
    # behind the egg, towards the eye: N.L < 0 on all the egg shows but its rim, where a
    # highlight computed without the N.L > 0 test shows
    "back": """
lights:
  - {name: rim, type: directional, direction: [0.15, 0.1, 1], ambient: [0.2, 0.3, 0.1],
     diffuse: [0.6, 0.5, 0.9], specular: [1.0, 0.9, 0.6]}
""",
}
"""The light of each scene, by the scene's name (the first three: the light's type)."""

SHININESS = {"point": 24, "directional": 60, "spot": 12, "back": 3}


def scene(name: str, model: str, function: tuple[str, str] | None) -> Scene:
    """Diagnostic scene `name` (a key of LIGHTS) graded under `model`, drawn with the
    student's `function` (path, text) or, None, the built-in formula."""
    text = _COMMON % {"model": model, "shininess": SHININESS[name]} + LIGHTS[name]
    loaded = load_scene_text(text, name=f"<grade scene {name}>")
    if function is None:
        return loaded
    path, source = function
    lighting = dataclasses.replace(loaded.lighting, function=str(Path(path)),
                                   function_source=source)
    return dataclasses.replace(loaded, lighting=lighting)


def light_name(name: str) -> str:
    return load_scene_text(_COMMON % {"model": "phong", "shininess": 1} + LIGHTS[name]
                           ).lights[0].name
