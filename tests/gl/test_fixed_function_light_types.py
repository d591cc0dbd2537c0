"""Directional and spot lights, two-sided lighting and back materials against Mesa's real
fixed-function pipeline (issue 12): fixed cases and a property test of random GL states.

Like for like: the `fixed-function` preset (blinn, gouraud, infinite viewer, attenuated
ambient), so the spot's cone and exponent apply per vertex on both sides, as OpenGL 1.x
applies them. ``pytest -s`` prints the measured differences (levels of 255, interior pixels).
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest
from fixed_function import FixedFunctionUnavailable, render_fixed_function_many
from test_fixed_function import fixed_function_lighting, interior_error, needs_teapot, report

from eggscene.cpu import reference
from eggscene.scene import (
    Attenuation,
    Camera,
    Egg,
    Light,
    Material,
    Node,
    Orbit,
    Scene,
    Teapot,
    Window,
)
from eggscene.scene.light import Spot

SIZE = (96, 96)
PROPERTY_SIZE = (64, 64)
PROPERTY_COUNT = 200
LIMIT = 1.0  # levels of 255 on interior pixels, max; today's is 0

EGG = Egg(48)
TEAPOT = Teapot(8, size=3.0)
WHITE = Material(ambient=(0.3, 0.3, 0.3), diffuse=(0.8, 0.8, 0.8), specular=(0.6, 0.6, 0.6),
                 shininess=30)  # fmt: skip
RED = Material(ambient=(0.3, 0.05, 0.05), diffuse=(0.9, 0.15, 0.1), specular=(0.5, 0.5, 0.5),
               shininess=10)  # fmt: skip


def lighting(two_sided: bool = False):
    return dataclasses.replace(fixed_function_lighting(), two_sided=two_sided)


def scene(objects, lights, camera=None, two_sided=False, size=SIZE) -> Scene:
    camera = camera or Camera(eye=(0, 0, 14), fov_y=math.radians(50))
    return Scene("ff", window=Window(size=size), camera=camera, lighting=lighting(two_sided),
                 objects=tuple(objects), lights=tuple(lights))  # fmt: skip


def egg(**node) -> Node:
    return Node("egg", EGG, WHITE, position=(0.0, -5.0, 0.0), **node)


def spot_light(name, position=None, orbit=None, cutoff=30.0, exponent=4.0, **cone) -> Light:
    return Light(name, type="spot", ambient=(0.1, 0.1, 0.1), position=position, orbit=orbit,
                 spot=Spot(cutoff=math.radians(cutoff), exponent=exponent, **cone))  # fmt: skip


def sun(direction=(-0.5, -0.4, -1.0), color=(0.9, 0.8, 0.6)) -> Light:
    return Light("sun", type="directional", position=None, direction=direction,
                 diffuse=color, specular=color, ambient=(0.05, 0.05, 0.05))  # fmt: skip


def inside_camera() -> Camera:
    return Camera(eye=(0.0, -1.0, 2.5), target=(0.0, 0.5, -3.0), fov_y=math.radians(60),
                  near=0.1)  # fmt: skip


FIXED: dict[str, object] = {
    "a spot above the teapot": pytest.param(
        lambda: scene([Node("teapot", TEAPOT, WHITE)],
                      [spot_light("lamp", (0.0, 8.0, 3.0), cutoff=25, exponent=6,
                                  target=(0.0, 0.0, 0.0))],
                      camera=Camera(eye=(0, 6, 11), target=(0, 0.5, 0))),  # fmt: skip
        marks=needs_teapot,
    ),
    "a directional and a point light on the egg": lambda: scene(
        [egg()], [sun(), Light("key", position=(6, 8, 12), attenuation=Attenuation(1, 0.05, 0))]
    ),
    "a spot on an orbit aimed by default": lambda: scene(
        [egg()], [spot_light("lamp", orbit=Orbit(12, math.radians(60), math.radians(25)),
                             cutoff=15, exponent=2)]  # fmt: skip
    ),
    "inside the egg, a light inside, a back material": lambda: scene(
        [egg(back_material=RED)], [Light("inner", ambient=(0.1, 0.1, 0.1), position=(0.5, 1, 0.5))],
        camera=inside_camera(), two_sided=True,
    ),
    "eight mixed lights": lambda: scene(
        [egg(back_material=RED)],
        [
            Light("p0", diffuse=(0.3, 0.1, 0.1), specular=(0.3, 0.1, 0.1), position=(8, 2, 9)),
            Light("p1", diffuse=(0.1, 0.3, 0.1), specular=(0.1, 0.3, 0.1), position=(-8, 4, 6),
                  attenuation=Attenuation(1, 0.02, 0.001)),
            dataclasses.replace(sun((0.3, -1.0, -0.4), (0.2, 0.2, 0.3)), name="d0"),
            dataclasses.replace(sun((-1.0, 0.2, -0.3), (0.2, 0.25, 0.1)), name="d1"),
            spot_light("s0", (0, 10, 4), cutoff=20, exponent=0),
            spot_light("s1", (-6, -3, 10), cutoff=35, exponent=20, target=(0, 0, 0)),
            spot_light("s2", orbit=Orbit(11, math.radians(-30), math.radians(-10)), cutoff=90,
                       exponent=5),
            spot_light("s3", (5, 5, 5), cutoff=180, exponent=0),
        ],
        two_sided=True,
    ),
}  # fmt: skip


@pytest.fixture(scope="module")
def fixed_function_gl():
    try:
        render_fixed_function_many([scene([], [])], (8, 8))
    except FixedFunctionUnavailable as error:
        pytest.skip(f"no OpenGL compatibility context for fixed-function lighting: {error}")


@pytest.fixture(scope="module")
def gpu(gl_context):
    from eggscene.gl import headless

    return headless


@pytest.mark.parametrize("label", list(FIXED))
def test_fixed_cases_match_fixed_function(fixed_function_gl, gpu, label):
    made = FIXED[label]
    the_scene = (made.values[0] if hasattr(made, "values") else made)()
    (old,) = render_fixed_function_many([the_scene], SIZE)
    new = gpu.render(the_scene, SIZE)
    frame = reference.render_frame(the_scene, SIZE)
    mean, worst = interior_error(new, old, frame.interior)
    report(f"GPU vs fixed-function: {label}", mean, worst, int(frame.interior.sum()))
    assert frame.interior.sum() > 300
    assert np.ptp(old[frame.interior]) > 30  # something is lit
    assert worst <= LIMIT, f"{label}: mean {mean:.3f} max {worst:.3f}"
    # and the reference agrees with both
    ref_mean, ref_worst = interior_error(old, frame.color * 255, frame.interior)
    assert ref_mean <= 0.5 and ref_worst <= 2.0, f"reference: {ref_mean:.3f} {ref_worst:.3f}"


# --- the property test ---------------------------------------------------------------------


def _colour(rng, high=1.0):
    return tuple(float(c) for c in rng.uniform(0.0, high, 3))


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_light(rng, index: int, inside: bool) -> Light:
    kind = rng.choice(["point", "directional", "spot"])
    colour = _colour(rng, 0.7)
    common = dict(diffuse=colour, specular=_colour(rng, 0.7) if rng.random() < 0.5 else colour,
                  ambient=_colour(rng, 0.2))  # fmt: skip
    if kind == "directional":
        if rng.random() < 0.3:
            orbit = Orbit(float(rng.uniform(5, 15)), float(rng.uniform(-np.pi, np.pi)),
                          float(rng.uniform(-1.4, 1.4)))  # fmt: skip
            return Light(f"l{index}", type="directional", position=None, orbit=orbit, **common)
        return Light(f"l{index}", type="directional", position=None,
                     direction=tuple(_unit(rng)), **common)  # fmt: skip
    radius = rng.uniform(0.5, 2.0) if inside else rng.uniform(6.0, 16.0)
    position = tuple(float(c) for c in _unit(rng) * radius)
    attenuation = Attenuation()
    if rng.random() < 0.5:
        attenuation = Attenuation(float(rng.uniform(0.5, 1.5)), float(rng.uniform(0, 0.1)),
                                  float(rng.uniform(0, 0.01)))  # fmt: skip
    if kind == "point":
        return Light(f"l{index}", position=position, attenuation=attenuation, **common)
    cutoff = 180.0 if rng.random() < 0.15 else float(rng.uniform(3.0, 90.0))
    exponent = 0.0 if rng.random() < 0.25 else float(
        rng.uniform(0, 10) if rng.random() < 0.5 else rng.uniform(0, 128)
    )
    aim = rng.random()
    if aim < 0.4:
        cone = {"target": tuple(float(c) for c in rng.uniform(-3, 3, 3))}
    elif aim < 0.8:
        cone = {"direction": tuple(_unit(rng))}
    else:
        cone = {"target": (0.0, 0.0, 0.0)}
    if np.allclose(cone.get("target", (9, 9, 9)), position):
        cone = {"direction": (0.0, -1.0, 0.0)}
    cone = Spot(cutoff=math.radians(cutoff), exponent=exponent, **cone)
    return Light(f"l{index}", type="spot", position=position, attenuation=attenuation, spot=cone,
                 **common)  # fmt: skip


def random_material(rng) -> Material:
    # Shininess 0 is left out: there Mesa's LIT gives no specular where N.H <= 0 and eggscene's
    # formula 0^0 = 1 wherever N.L > 0 (a difference older than issue 12, reported on it).
    return Material(ambient=_colour(rng, 0.5), diffuse=_colour(rng), specular=_colour(rng),
                    emission=_colour(rng, 0.2) if rng.random() < 0.2 else (0.0, 0.0, 0.0),
                    shininess=float(rng.choice([0.5, rng.uniform(0.5, 128)])))  # fmt: skip


def random_scene(rng, shapes) -> Scene:
    shape = shapes[int(rng.integers(len(shapes)))]
    inside = shape.kind == "egg" and rng.random() < 0.3
    lights = [random_light(rng, i, inside) for i in range(int(rng.integers(1, 9)))]
    two_sided = bool(rng.random() < 0.6) or inside
    back = random_material(rng) if rng.random() < 0.7 else None
    position = (0.0, -5.0, 0.0) if shape.kind == "egg" else (0.0, 0.0, 0.0)
    node = Node("thing", shape, random_material(rng), position=position, back_material=back)
    if inside:
        camera = Camera(eye=tuple(float(c) for c in rng.uniform(-0.8, 0.8, 3)),
                        target=tuple(float(c) for c in _unit(rng) * 3), fov_y=math.radians(60),
                        near=0.05)  # fmt: skip
    else:
        distance = rng.uniform(13, 22)
        camera = Camera(eye=tuple(float(c) for c in _unit(rng) * distance),
                        up=(0.0, 1.0, 0.0) if rng.random() < 0.9 else (1.0, 0.0, 0.0))  # fmt: skip
    return scene([node], lights, camera=camera, two_sided=two_sided, size=PROPERTY_SIZE)


def test_random_gl_states_match_fixed_function(fixed_function_gl, gpu):
    from eggscene.geometry import teapot  # noqa: F401 - the teapot's mesh

    rng = np.random.default_rng(12)
    shapes = [Egg(24), Teapot(6, size=3.0)]
    scenes = []
    while len(scenes) < PROPERTY_COUNT:
        candidate = random_scene(rng, shapes)
        if abs(np.dot(_unit_of(candidate.camera), (0, 1, 0))) > 0.98:  # up along the view
            continue
        scenes.append(candidate)
    start = time.perf_counter()
    old = render_fixed_function_many(scenes, PROPERTY_SIZE)
    worst_all, means, pixels = 0.0, [], 0
    for i, (s, image) in enumerate(zip(scenes, old, strict=True)):
        interior = reference.coverage_mask(s, PROPERTY_SIZE)[1]
        new = gpu.render(s, PROPERTY_SIZE)
        if interior.sum() == 0:
            continue
        mean, worst = interior_error(new, image, interior)
        means.append(mean)
        pixels += int(interior.sum())
        assert worst <= LIMIT, f"state {i}: max {worst:.3f} levels, {s}"
        worst_all = max(worst_all, worst)
    elapsed = time.perf_counter() - start
    print(f"\n  {len(scenes)} random GL states ({len(means)} with interior pixels, {pixels} px) "
          f"in {elapsed:.1f} s: max {worst_all:.3f}, mean {np.mean(means):.4f} levels")  # fmt: skip
    assert len(means) >= 0.9 * PROPERTY_COUNT


def _unit_of(camera: Camera) -> np.ndarray:
    v = np.subtract(camera.target, camera.eye)
    return v / np.linalg.norm(v)
