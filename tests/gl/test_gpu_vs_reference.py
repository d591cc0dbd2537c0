"""The GPU renderer against the CPU reference, option by option and on the seed scenes.

Both draw the same float32 meshes with the same camera; the reference evaluates the formula
in float64 (`eggscene.cpu.reference`). On interior pixels (away from silhouettes and depth jumps,
where coverage rules may differ) the GPU image must be within a couple of levels of 255.
``pytest -s`` prints a table of the mean and max errors.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from eggscene import geometry
from eggscene.config.loader import load_scene
from eggscene.cpu import reference
from eggscene.geometry.transform import normal_matrix
from eggscene.scene import (
    Attenuation,
    Camera,
    Egg,
    Light,
    Lighting,
    Material,
    Node,
    Rotation,
    Scene,
    Window,
)

SCENES = Path(__file__).resolve().parents[2] / "scenes"
SIZE = (96, 96)
# Levels of 255 over interior pixels: float32 on the GPU against float64, plus the 8-bit
# rounding of the GPU image (up to 0.5 by itself).
MEAN_LIMIT, MAX_LIMIT = 0.5, 2.0
# Flat shading (one colour per triangle) and faceted normals jump across triangle edges; a
# float32 rasteriser with snapped vertices may give pixels this close to an edge to the
# neighbouring triangle.
FLAT_EDGE_MARGIN = 0.05  # pixels

EXERCISE_ATT = Attenuation(1.0, 0.05, 0.001)
WHITE_SHINY = Material(ambient=(1, 1, 1), diffuse=(1, 1, 1), specular=(1, 1, 1), shininess=20)
GREYISH = Material(
    ambient=(0.3, 0.3, 0.3), diffuse=(0.6, 0.5, 0.4), specular=(0.8, 0.8, 0.8), shininess=30
)
KEY_LIGHT = Light("key", ambient=(0.1, 0.1, 0.1), position=(6.0, 8.0, 12.0))
EGG = Egg(64)


def egg_scene(
    lighting: Lighting = Lighting(),  # noqa: B008 - frozen dataclasses, never mutated
    material: Material = GREYISH,
    lights: tuple[Light, ...] = (KEY_LIGHT,),
    **node: object,
) -> Scene:
    """The egg centred in a 96x96 frame, lit by `lights`."""
    return Scene(
        "option",
        window=Window(size=SIZE),
        camera=Camera(eye=(0.0, 0.0, 14.0), fov_y=math.radians(50)),
        lighting=lighting,
        objects=(Node("egg", EGG, material, position=(0.0, -5.0, 0.0), **node),),
        lights=lights,
    )


def orbiting(name: str, color, radius: float, azimuth: float, elevation: float) -> Light:
    from eggscene.scene import Orbit

    orbit = Orbit(radius, math.radians(azimuth), math.radians(elevation))
    return Light(
        name,
        diffuse=color,
        specular=color,
        ambient=(0.1, 0.1, 0.1),
        position=None,
        orbit=orbit,
        attenuation=EXERCISE_ATT,
    )


MIRROR_NODE = {
    "rotation": Rotation(axis=(0.0, 1.0, 0.0), angle=math.radians(40)),
    "scale": (-1.0, 1.0, 1.0),
}

OPTIONS: dict[str, Scene] = {
    "phong model, phong shading, local viewer": egg_scene(),
    "blinn model": egg_scene(Lighting(model="blinn")),
    "infinite viewer": egg_scene(Lighting(viewer="infinite")),
    "blinn, infinite viewer": egg_scene(Lighting(model="blinn", viewer="infinite")),
    "gouraud shading": egg_scene(Lighting(shading="gouraud")),
    "flat shading": egg_scene(Lighting(shading="flat")),
    "attenuation (1, 0.05, 0.001)": egg_scene(
        lights=(dataclasses.replace(KEY_LIGHT, attenuation=EXERCISE_ATT),)
    ),
    "attenuated ambient": egg_scene(
        Lighting(attenuate_ambient=True),
        lights=(dataclasses.replace(KEY_LIGHT, ambient=(0.4, 0.4, 0.4), attenuation=EXERCISE_ATT),),
    ),
    "global ambient": egg_scene(Lighting(global_ambient=(0.2, 0.1, 0.3))),
    "emission": egg_scene(material=dataclasses.replace(GREYISH, emission=(0.15, 0.3, 0.0))),
    "shininess 0": egg_scene(
        material=dataclasses.replace(GREYISH, specular=(0.2, 0.2, 0.2), shininess=0.0)
    ),
    "two coloured lights": egg_scene(
        material=WHITE_SHINY,
        lights=(
            orbiting("blue", (0, 0, 1), 10, 45, 20),
            orbiting("yellow", (1, 1, 0), 12, 200, -10),
        ),
    ),
    "eight lights": egg_scene(
        material=dataclasses.replace(GREYISH, diffuse=(0.2, 0.2, 0.2), specular=(0.3, 0.3, 0.3)),
        lights=tuple(
            orbiting(
                f"l{i}", (0.3 + 0.1 * (i % 3), 0.2 + 0.1 * (i % 4), 0.5), 11, 45 * i, 15 - 5 * i
            )
            for i in range(8)
        ),
    ),
    "rotated, non-uniformly scaled node": egg_scene(
        rotation=Rotation(axis=(1.0, 0.0, 0.0), angle=math.radians(30)), scale=(1.0, 0.7, 1.3)
    ),
    "mirrored node (negative scale)": egg_scene(
        rotation=Rotation(axis=(0.0, 1.0, 0.0), angle=math.radians(40)), scale=(-1.0, 1.0, 1.0)
    ),
    "fixed-function preset, shininess above its limit": egg_scene(
        Lighting(
            model="blinn",
            shading="gouraud",
            viewer="infinite",
            global_ambient=(0.2, 0.2, 0.2),
            attenuate_ambient=True,
            preset="fixed-function",
            shininess_limit=128.0,
        ),
        material=dataclasses.replace(GREYISH, shininess=500.0),
        lights=(dataclasses.replace(KEY_LIGHT, attenuation=EXERCISE_ATT),),
    ),
}

# ---- issue 12: directional and spot lights, two-sided lighting -----------------------------

AMBIENT_SCENE = Lighting(global_ambient=(0.15, 0.15, 0.15))  # an unlit egg is still drawn


def spot(name: str = "lamp", position=(0.0, 6.0, 10.0), cutoff: float = 40.0,
         exponent: float = 4.0, **spot_keys: object) -> Light:
    from eggscene.scene.light import Spot

    cone = Spot(cutoff=math.radians(cutoff), exponent=exponent, **spot_keys)
    return Light(name, type="spot", ambient=(0.1, 0.1, 0.1), position=position, spot=cone)


def inside_the_egg(shading: str = "phong", **lighting: object) -> Scene:
    """The camera and a point light inside the egg: only back faces are seen, lit (with
    two_sided) by -N and the red back material."""
    scene = egg_scene(
        Lighting(shading=shading, two_sided=True, **lighting),
        lights=(Light("inner", ambient=(0.1, 0.1, 0.1), position=(0.5, 1.0, 0.5)),),
        back_material=Material(ambient=(0.2, 0.05, 0.05), diffuse=(0.9, 0.2, 0.1),
                               specular=(0.6, 0.6, 0.6), shininess=12),  # fmt: skip
    )
    camera = Camera(eye=(0.0, -1.0, 2.5), target=(0.0, 0.5, -3.0), fov_y=math.radians(60),
                    near=0.1)  # fmt: skip
    return dataclasses.replace(scene, camera=camera)


SUN = Light("sun", type="directional", position=None, direction=(-0.6, -0.5, -1.0),
            ambient=(0.1, 0.1, 0.1), diffuse=(1.0, 0.9, 0.7), specular=(1.0, 0.9, 0.7))  # fmt: skip
LIGHT_TYPES: dict[str, Scene] = {
    "directional light": egg_scene(lights=(SUN,)),
    "directional light on an orbit": egg_scene(
        lights=(dataclasses.replace(orbiting("sun", (1, 1, 1), 10, 60, 30), type="directional",
                                    attenuation=Attenuation()),)  # fmt: skip
    ),
    "directional and point light, blinn, infinite viewer": egg_scene(
        Lighting(model="blinn", viewer="infinite"), lights=(SUN, KEY_LIGHT)
    ),
    "spot, the egg inside the cone": egg_scene(AMBIENT_SCENE, lights=(spot(cutoff=60),)),
    "spot, the egg outside the cone": egg_scene(
        AMBIENT_SCENE, lights=(spot(direction=(0.0, 1.0, 0.0)), KEY_LIGHT)
    ),
    "spot, the cone's edge across the egg, exponent 0": egg_scene(
        AMBIENT_SCENE, lights=(spot(cutoff=14, exponent=0.0),)
    ),
    "spot, exponent 40, cutoff 90": egg_scene(
        AMBIENT_SCENE, lights=(spot(cutoff=90, exponent=40.0, target=(0.0, 2.0, 0.0)),)
    ),
    "spot with attenuation and attenuated ambient": egg_scene(
        Lighting(attenuate_ambient=True, global_ambient=(0.1, 0.1, 0.1)),
        lights=(dataclasses.replace(spot(cutoff=25, exponent=2), ambient=(0.4, 0.4, 0.4),
                                    attenuation=EXERCISE_ATT),)  # fmt: skip
    ),
    "spot, gouraud": egg_scene(
        Lighting(shading="gouraud", global_ambient=(0.15, 0.15, 0.15)),
        lights=(spot(cutoff=30, exponent=8),),
    ),
    "spot, flat": egg_scene(
        Lighting(shading="flat", global_ambient=(0.15, 0.15, 0.15)),
        lights=(spot(cutoff=30, exponent=8),),
    ),
    "two-sided, back material, inside the egg": inside_the_egg(),
    "two-sided, inside the egg, gouraud": inside_the_egg("gouraud"),
    "two-sided, inside the egg, flat": inside_the_egg("flat"),
    "two-sided, inside the egg, a spot and the sun": dataclasses.replace(
        inside_the_egg(), lights=(spot(position=(0.0, 2.0, 0.0), target=(0.0, -3.0, -2.0),
                                       cutoff=35, exponent=2), SUN)  # fmt: skip
    ),
    "two-sided, mirrored node, outside": egg_scene(
        Lighting(two_sided=True), back_material=Material(diffuse=(1, 0, 0)), **MIRROR_NODE
    ),
}


def cone_edges(scene: Scene, time: float = 0.0) -> np.ndarray:
    """(H, W) bool: pixels whose reference colour changes when a spot's cutoff moves by
    0.05 degrees either way: the cone's edge, where the spot factor jumps and float32's
    cos(cutoff) may put a pixel on the other side."""
    def moved(delta: float) -> np.ndarray:
        lights = tuple(
            dataclasses.replace(li, spot=dataclasses.replace(
                li.spot, cutoff=min(li.spot.cutoff + delta, math.pi / 2)))
            if li.type == "spot" and li.spot.cutoff < math.pi else li
            for li in scene.lights
        )  # fmt: skip
        return reference.render(dataclasses.replace(scene, lights=lights), SIZE, time)

    step = math.radians(0.05)
    return np.any(np.abs(moved(step) - moved(-step)) > 0, axis=2)


@pytest.mark.parametrize("label", list(LIGHT_TYPES))
def test_gpu_matches_reference_per_light_type(gpu, table, label):
    scene = LIGHT_TYPES[label]
    edge = cone_edges(scene) if any(li.type == "spot" for li in scene.lights) else None
    mean, worst = compare(gpu, scene, 0.0, label, table, exclude=edge)
    assert mean <= MEAN_LIMIT and worst <= MAX_LIMIT, f"{label}: mean {mean:.3f} max {worst:.3f}"


def test_the_spot_and_back_cases_show_what_they_claim(gpu):
    # Not vacuous: the cone's edge crosses the egg, the outside spot lights nothing, and the
    # inside of the egg is red (its back material), not the front's grey.
    edge_scene = LIGHT_TYPES["spot, the cone's edge across the egg, exponent 0"]
    assert cone_edges(edge_scene).sum() > 5
    frame = reference.render_frame(edge_scene, SIZE)
    brightness = frame.color.sum(axis=2)[frame.interior]
    unlit = np.isclose(brightness, brightness.min())
    assert 0.1 < unlit.mean() < 0.9  # both sides of the edge are on the egg
    outside = reference.render_frame(LIGHT_TYPES["spot, the egg outside the cone"], SIZE)
    no_spot = dataclasses.replace(LIGHT_TYPES["spot, the egg outside the cone"],
                                  lights=(KEY_LIGHT,))  # fmt: skip
    np.testing.assert_allclose(outside.color, reference.render(no_spot, SIZE))
    inside = gpu.render(LIGHT_TYPES["two-sided, back material, inside the egg"], SIZE)
    centre = inside[40:56, 40:56].reshape(-1, 3).astype(int)
    assert np.all(centre[:, 0] > centre[:, 1] + 20)
    one_sided = dataclasses.replace(
        LIGHT_TYPES["two-sided, back material, inside the egg"],
        lighting=Lighting(two_sided=False),
    )
    grey = gpu.render(one_sided, SIZE)[40:56, 40:56].reshape(-1, 3).astype(int)
    assert np.abs(grey[:, 0] - grey[:, 1]).max() < 30


# The shapes' normal modes (SCENE_FORMAT.md, objects.normals), on the same egg.
for _mode in ("none", "faceted"):
    _scene = egg_scene()
    _node = dataclasses.replace(_scene.objects[0], shape=dataclasses.replace(EGG, normals=_mode))
    OPTIONS[f"normals: {_mode}"] = dataclasses.replace(_scene, objects=(_node,))

SEEDS = {  # file name: animation time (egg_yellow spins)
    "teapot": 0.0,
    "egg_no_normals": 0.0,
    "egg_yellow": 1.0,
    "two_lights": 0.0,
}


@pytest.fixture(scope="module")
def gpu(gl_context):
    """`eggscene.gl.headless`, in the shared headless context (conftest skips without one)."""
    from eggscene.gl import headless

    return headless


@pytest.fixture(scope="module")
def table():
    """Collects (label, interior pixels, mean, max) and prints them after the module."""
    rows: list[tuple[str, int, float, float]] = []
    yield rows
    if rows:
        print("\n\nGPU vs CPU reference, levels of 255 over interior pixels")
        print(f"  {'case':<44} {'pixels':>6} {'mean':>7} {'max':>7}")
        for label, pixels, mean, worst in rows:
            print(f"  {label:<44} {pixels:6d} {mean:7.3f} {worst:7.3f}")


def compare(
    gpu, scene: Scene, time: float, label: str, table, exclude: np.ndarray | None = None
) -> tuple[float, float]:
    image = gpu.render(scene, SIZE, time)
    frame = reference.render_frame(scene, SIZE, time)
    mask = frame.interior if exclude is None else frame.interior & ~exclude
    faceted = any(item.node.shape.normals == "faceted" for item in scene.draw_items(time))
    if scene.lighting.shading == "flat" or faceted:  # the colour jumps at triangle edges
        mask = mask & (frame.edge_distance > FLAT_EDGE_MARGIN)
    assert image.shape == frame.color.shape and image.dtype == np.uint8
    assert mask.sum() > 300, f"{label}: only {mask.sum()} interior pixels to compare"
    diff = np.abs(image.astype(np.float64) - frame.color * 255)[mask]
    mean, worst = float(diff.mean()), float(diff.max())
    table.append((label, int(mask.sum()), mean, worst))
    # Coverage agrees but for a rim of silhouette pixels.
    drawn = np.any(image != np.round(np.asarray(scene.window.background) * 255), axis=2)
    assert np.mean(drawn != frame.covered) < 0.02, f"{label}: coverage differs"
    return mean, worst


@pytest.mark.parametrize("label", list(OPTIONS))
def test_gpu_matches_reference_per_option(gpu, table, label):
    mean, worst = compare(gpu, OPTIONS[label], 0.0, label, table)
    assert mean <= MEAN_LIMIT and worst <= MAX_LIMIT, f"{label}: mean {mean:.3f} max {worst:.3f}"


@pytest.mark.parametrize("name", list(SEEDS))
def test_gpu_matches_reference_on_seed_scenes(gpu, table, name):
    path = SCENES / f"{name}.yaml"
    if not path.exists():
        pytest.skip(f"{path.name} not written yet")
    scene = load_scene(path)
    mean, worst = compare(gpu, scene, SEEDS[name], f"scenes/{name}.yaml t={SEEDS[name]}", table)
    assert mean <= MEAN_LIMIT and worst <= MAX_LIMIT, f"{name}: mean {mean:.3f} max {worst:.3f}"


def test_comparison_can_fail(gpu):
    # The check is not vacuous: a visibly different lighting (blinn against phong, the
    # highlight is wider) is far outside the limits.
    phong, blinn = OPTIONS["phong model, phong shading, local viewer"], OPTIONS["blinn model"]
    image = gpu.render(phong, SIZE)
    frame = reference.render_frame(blinn, SIZE)
    diff = np.abs(image.astype(np.float64) - frame.color * 255)[frame.interior]
    assert diff.max() > 10 * MAX_LIMIT


# ---- flat shading: one colour per triangle, lit at its centroid ----------------------------

COARSE_EGG = Egg(8)  # triangles several pixels across at 96 x 96
MIRROR = {
    "rotation": Rotation(axis=(0.0, 1.0, 0.0), angle=math.radians(40)),
    "scale": (-1.0, 1.0, 1.0),
}


def coarse_egg(shading: str, normals: str = "analytic", **node: object) -> Scene:
    scene = egg_scene(Lighting(shading=shading), **node)
    shape = dataclasses.replace(COARSE_EGG, normals=normals)
    return dataclasses.replace(scene, objects=(dataclasses.replace(scene.objects[0], shape=shape),))


def triangles_well_inside(frame: reference.Frame, least: int = 6) -> dict[int, np.ndarray]:
    """Triangle -> (H, W) mask of its pixels half a pixel or more from its edges (any
    rasteriser gives those to it), for the triangles with `least` such pixels or more."""
    safe = frame.interior & (frame.edge_distance > 0.5)
    ids, counts = np.unique(frame.triangle[safe], return_counts=True)
    return {int(t): safe & (frame.triangle == t) for t in ids[counts >= least]}


@pytest.mark.parametrize("node", [{}, MIRROR], ids=["plain", "mirrored"])
def test_flat_shading_fills_each_triangle_with_the_formula_at_its_centroid(gpu, node):
    scene = coarse_egg("flat", **node)
    image = gpu.render(scene, SIZE).astype(np.float64)
    frame = reference.render_frame(scene, SIZE)
    # The formula by hand: the centroid and the outward face normal in eye space, the normal
    # carried by the normal matrix (outward whatever the winding does under a mirror).
    view = scene.camera.view_matrix()
    model_view = view @ scene.draw_items()[0].model_matrix
    mesh = geometry.build(COARSE_EGG)
    p = mesh.positions.astype(np.float64)[mesh.triangles]  # (T, 3, 3) object space
    centroid = p.mean(axis=1) @ model_view[:3, :3].T + model_view[:3, 3]  # eye space
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]) @ normal_matrix(model_view).T
    lights = reference.eye_lights(scene.lights, view)
    expected = reference.shade(centroid, face, GREYISH, lights, scene.lighting) * 255
    inside = triangles_well_inside(frame)
    assert len(inside) >= 12 and sum(m.sum() for m in inside.values()) > 1000
    worst = 0.0
    for t, mask in inside.items():
        colors = image[mask]
        assert np.all(colors == colors[0]), f"triangle {t}: {np.unique(colors, axis=0)}"
        worst = max(worst, float(np.abs(colors[0] - expected[t]).max()))
    assert worst <= 1.0, f"max {worst:.3f} levels from the formula at the centroid"


def test_flat_shading_differs_from_faceted_normals_in_the_highlight(gpu):
    # Faceted normals light every fragment with the face normal: the highlight still moves
    # across a triangle. Flat shading lights the triangle once.
    flat_scene, faceted_scene = coarse_egg("flat"), coarse_egg("phong", normals="faceted")
    flat = gpu.render(flat_scene, SIZE).astype(np.float64)
    faceted = gpu.render(faceted_scene, SIZE).astype(np.float64)
    inside = triangles_well_inside(reference.render_frame(flat_scene, SIZE))
    brightest = max(inside, key=lambda t: faceted[inside[t]].sum(axis=1).max())
    mask = inside[brightest]
    assert np.ptp(flat[mask], axis=0).max() == 0
    assert np.ptp(faceted[mask], axis=0).max() > 10  # the highlight varies across it
    assert np.abs(flat[mask] - faceted[mask]).max() > 10
