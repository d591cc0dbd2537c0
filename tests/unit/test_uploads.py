"""The upload policy: values beyond float32 clipped to its largest, nothing else touched."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np

from eggscene.scene import Attenuation, Egg, Light, Lighting, Material, Node, Scene
from eggscene.shading import uploads
from eggscene.shading.assemble import assemble
from eggscene.shading.program import ProgramKey

HUGE = (1e39, 1.0, 0.5)
CLIPPED = (uploads.FLOAT32_MAX, 1.0, 0.5)


def scene_with(material: Material, light: Light, global_ambient=(0.0, 0.0, 0.0)) -> Scene:
    child = Node("child", shape=Egg(8), material=material)
    parent = Node("parent", shape=Egg(8), material=material, children=(child,))
    return Scene("t", lighting=Lighting(global_ambient=global_ambient), materials=(material,),
                 objects=(parent,), lights=(light,))  # fmt: skip


def test_float32_max_is_float32s_largest_and_the_shaders():
    assert uploads.FLOAT32_MAX == float(np.finfo(np.float32).max)
    text = assemble(ProgramKey(), "fragment").text  # as safe_math's caps see it
    literal = re.search(r"^#define FLOAT32_MAX (\S+)$", text, re.M).group(1)
    assert float(np.float32(literal)) == uploads.FLOAT32_MAX


def test_float32_keeps_finite_values_finite():
    values = uploads.float32([[1e39, -1e39, 0.25], [1e300, 3.0, -0.0]])
    assert values.dtype == np.float32 and values.shape == (2, 3)
    assert values.tolist() == [[uploads.FLOAT32_MAX, -uploads.FLOAT32_MAX, 0.25],
                               [uploads.FLOAT32_MAX, 3.0, 0.0]]  # fmt: skip


def test_a_scene_within_float32_is_returned_as_is():
    scene = scene_with(Material(diffuse=(4.0, 4.0, 4.0), shininess=1e30), Light("l"))
    assert uploads.as_uploaded(scene) is scene


def test_every_colour_attenuation_and_shininess_is_clipped():
    material = Material(ambient=HUGE, diffuse=HUGE, specular=HUGE, shininess=1e39,
                        emission=HUGE, name="m")  # fmt: skip
    light = Light("l", diffuse=HUGE, specular=HUGE, ambient=HUGE,
                  attenuation=Attenuation(1e39, 0.5, 1e300), position=(1e39, 0.0, 0.0))  # fmt: skip
    scene = scene_with(material, light, global_ambient=HUGE)
    uploaded = uploads.as_uploaded(scene)
    assert uploaded is not scene
    assert uploaded.lighting.global_ambient == CLIPPED
    expected = Material(ambient=CLIPPED, diffuse=CLIPPED, specular=CLIPPED,
                        shininess=uploads.FLOAT32_MAX, emission=CLIPPED, name="m")  # fmt: skip
    parent = uploaded.objects[0]
    assert parent.material == expected and parent.children[0].material == expected
    assert uploaded.materials == (expected,)
    (li,) = uploaded.lights
    assert (li.diffuse, li.specular, li.ambient) == (CLIPPED,) * 3
    big = uploads.FLOAT32_MAX
    assert li.attenuation == Attenuation(big, 0.5, big)
    # positions are not uniforms as given: the renderer clips them once in eye space
    assert li.position == (1e39, 0.0, 0.0)
    assert uploaded.objects[0].shape == scene.objects[0].shape
    assert uploaded.camera == scene.camera and uploaded.title == scene.title


def test_imports_no_gl():
    """tools.stiff and the reference's users hold the GPU to it without a context."""
    code = (
        "import sys, eggscene.shading.uploads\n"
        "assert not [m for m in sys.modules if m.split('.')[0] == 'pyglet'], 'pyglet imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
