"""The renderer against the lighting formula worked out by hand, pixel by pixel.

The scene is a UV sphere of radius 5 at the origin (tests/conftest.py) seen from (0, 0, 20)
at 65 x 65, so the centre pixel's ray hits the pole vertex (0, 0, 5) with normal (0, 0, 1)
exactly. For other pixels the ray is intersected with the mesh's triangles here, which gives
the point, the triangle and the barycentric weights the rasteriser interpolates with; the
formula of SCENE_FORMAT.md is then evaluated in float64 for phong shading (at the point),
gouraud (at the corners, interpolated) and flat (once, at the triangle's centroid).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import StandIn, uv_sphere

from eggscene.geometry.mesh import Mesh
from eggscene.geometry.transform import rotate
from eggscene.gl.headless import Offscreen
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
    Spin,
    Window,
)
from eggscene.shading.program import ShaderError
from eggscene.shading.uploads import FLOAT32_MAX

Renderer = pytest.importorskip(
    "eggscene.gl.renderer", reason="pyglet's OpenGL (EGL) cannot be loaded here"
).Renderer

SIZE = (65, 65)
SPHERE = StandIn("sphere", 64)  # drawn with the conftest mesh, never built
MATERIAL = Material(
    ambient=(0.2, 0.3, 0.4), diffuse=(0.6, 0.5, 0.4), specular=(0.5, 0.5, 0.5), shininess=20.0
)
LIGHT = Light(
    "key",
    diffuse=(1.0, 0.9, 0.8),
    specular=(1.0, 1.0, 1.0),
    ambient=(0.1, 0.1, 0.1),
    position=(6.0, 6.0, 10.0),
)
ATTENUATION = Attenuation(1.0, 0.05, 0.001)


def make_scene(
    lights: tuple[Light, ...] = (LIGHT,),
    material: Material = MATERIAL,
    background: tuple[float, float, float] = (0.0, 0.0, 0.0),
    node: Node | None = None,
    **lighting: object,
) -> Scene:
    node = node or Node("ball", shape=SPHERE, material=material)
    return Scene(
        title="test",
        window=Window(SIZE, background),
        camera=Camera(eye=(0.0, 0.0, 20.0)),
        lighting=Lighting(**lighting),
        objects=(node,),
        lights=lights,
    )


@pytest.fixture(scope="module")
def renderer(gl_context: None, sphere: Mesh) -> Renderer:
    r = Renderer(make_scene(), meshes={SPHERE: sphere})
    yield r
    r.delete()


@pytest.fixture(scope="module")
def target(gl_context: None) -> Offscreen:
    with Offscreen(SIZE) as t:
        yield t


def draw(renderer: Renderer, target: Offscreen, scene: Scene, **options: object) -> np.ndarray:
    """(H, W, 3) float64 in 0..255, top row first."""
    renderer.set_scene(scene)
    target.draw(renderer, **options)
    return target.read().astype(np.float64)


# ---- the formula, by hand -------------------------------------------------------------------


def hand_shade(p: np.ndarray, n: np.ndarray, scene: Scene, material: Material) -> np.ndarray:
    """SCENE_FORMAT.md's formula at one point: p, n (3,) eye space; RGB, not clamped."""
    lighting = scene.lighting
    ka, kd, ks, ke = (
        np.array(c)
        for c in (material.ambient, material.diffuse, material.specular, material.emission)
    )
    shininess = lighting.shininess(material)
    length = np.linalg.norm(n)
    n = n / length if length > 0 else np.zeros(3)
    v = -p / np.linalg.norm(p) if lighting.viewer == "local" else np.array([0.0, 0.0, 1.0])
    view = scene.camera.view_matrix()
    color = ke + ka * np.array(lighting.global_ambient)
    for light in scene.enabled_lights:
        q = (view @ np.append(light.world_position(), 1.0))[:3]  # eye space
        d = np.linalg.norm(q - p)
        el = (q - p) / d
        a = light.attenuation
        att = 1.0 / (a.constant + a.linear * d + a.quadratic * d * d)
        color = color + ka * np.array(light.ambient) * (att if lighting.attenuate_ambient else 1)
        n_dot_l = n @ el
        if n_dot_l > 0:
            if lighting.model == "phong":
                s = (2 * n_dot_l * n - el) @ v
            else:
                h = el + v
                s = n @ (h / np.linalg.norm(h))
            spec = 1.0 if shininess == 0 else max(s, 0.0) ** shininess
            color = color + att * (
                kd * np.array(light.diffuse) * n_dot_l + ks * np.array(light.specular) * spec
            )
    return color


def pixel_ray(scene: Scene, col: int, row: int) -> tuple[np.ndarray, np.ndarray]:
    """(origin, direction) in world space through the centre of pixel (col, row), top row 0."""
    width, height = SIZE
    x = (col + 0.5) / width * 2 - 1
    y = 1 - (row + 0.5) / height * 2
    t = math.tan(scene.camera.fov_y / 2)
    direction_eye = np.array([x * t * width / height, y * t, -1.0])
    inverse = np.linalg.inv(scene.camera.view_matrix())
    return inverse[:3, 3], inverse[:3, :3] @ direction_eye


def ray_hit(mesh: Mesh, origin: np.ndarray, direction: np.ndarray) -> tuple[int, np.ndarray]:
    """(triangle, barycentric weights (3,)) of the nearest hit (Moller-Trumbore), object =
    world space here."""
    p = mesh.positions.astype(np.float64)
    a, b, c = (p[mesh.triangles[:, i]] for i in range(3))
    e1, e2 = b - a, c - a
    pv = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, pv)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        tv = origin - a
        u = np.einsum("ij,ij->i", tv, pv) * inv
        qv = np.cross(tv, e1)
        v = (qv @ direction) * inv
        t = np.einsum("ij,ij->i", e2, qv) * inv
    ok = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    index = int(np.argmin(np.where(ok, t, np.inf)))
    assert ok[index], "the ray misses the mesh"
    return index, np.array([1 - u[index] - v[index], u[index], v[index]])


def predict(scene: Scene, mesh: Mesh, col: int, row: int) -> tuple[np.ndarray, float]:
    """The colour (RGB in [0, 1]) the formula gives at a pixel of the sphere scene, and the
    pixel's smallest barycentric weight (how far it is from its triangle's edges)."""
    material = scene.objects[0].material
    view = scene.camera.view_matrix()
    triangle, w = ray_hit(mesh, *pixel_ray(scene, col, row))
    corners = mesh.triangles[triangle]
    positions = mesh.positions[corners].astype(np.float64)  # (3, 3) world space
    normals = mesh.normals[corners].astype(np.float64)
    eye = positions @ view[:3, :3].T + view[:3, 3]  # eye space (view has no scale)
    normals = normals @ view[:3, :3].T
    shading = scene.lighting.shading
    if shading == "gouraud":
        colors = [np.clip(hand_shade(eye[i], normals[i], scene, material), 0, 1) for i in range(3)]
        return w @ np.array(colors), float(w.min())
    if shading == "flat":  # one colour per triangle: its centroid, its face normal
        n = np.cross(eye[1] - eye[0], eye[2] - eye[0])
        return np.clip(hand_shade(eye.mean(axis=0), n, scene, material), 0, 1), float(w.min())
    return np.clip(hand_shade(w @ eye, w @ normals, scene, material), 0, 1), float(w.min())


def interior_pixels(scene: Scene, mesh: Mesh, count: int = 12) -> list[tuple[int, int]]:
    """Pixels on the sphere whose centres are well inside a triangle, spread over the disc."""
    rng = np.random.default_rng(7)
    out = []
    while len(out) < count:
        col, row = (int(x) for x in rng.integers(22, 43, size=2))
        if (col - 32) ** 2 + (row - 32) ** 2 > 10**2:  # the sphere is ~12 pixels across
            continue
        _, w = ray_hit(mesh, *pixel_ray(scene, col, row))
        if w.min() > 0.05:
            out.append((col, row))
    return out


def assert_matches_formula(
    image: np.ndarray, scene: Scene, mesh: Mesh, pixels: list[tuple[int, int]], levels: float
) -> np.ndarray:
    """Every pixel within `levels` of 255 of the formula; returns the predictions (N, 3)."""
    expected = np.array([predict(scene, mesh, c, r)[0] for c, r in pixels]) * 255
    got = np.array([image[r, c] for c, r in pixels])
    error = np.abs(got - expected)
    assert error.max() <= levels, (
        f"max error {error.max():.2f} levels at {pixels[error.max(1).argmax()]}"
    )
    return expected


# ---- the centre pixel: the point and normal known analytically -------------------------------


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("viewer", ["local", "infinite"])
def test_centre_pixel_is_the_formula_at_the_pole(renderer, target, model, viewer):
    lights = (replace(LIGHT, attenuation=ATTENUATION),)
    scene = make_scene(lights, model=model, viewer=viewer, global_ambient=(0.05, 0.05, 0.05))
    image = draw(renderer, target, scene)
    # Pixel (32, 32)'s centre is on the view axis: the ray meets the pole (0, 0, 5) world,
    # (0, 0, -15) eye, where the normal is (0, 0, 1).
    expected = np.clip(
        hand_shade(np.array([0.0, 0, -15]), np.array([0.0, 0, 1]), scene, MATERIAL), 0, 1
    )
    assert np.abs(image[32, 32] - expected * 255).max() <= 1.0


# ---- each option, pixel by pixel against the formula -----------------------------------------


def assert_option_matters(renderer, target, sphere, off: Scene, on: Scene, count: int = 12):
    """Both scenes draw as the formula says (within 1 level of 255), and the option changes
    the chosen pixels by more than 8 levels."""
    pixels, levels = interior_pixels(off, sphere, count), 1.0
    a = assert_matches_formula(draw(renderer, target, off), off, sphere, pixels, levels)
    b = assert_matches_formula(draw(renderer, target, on), on, sphere, pixels, levels)
    assert np.abs(a - b).max() > 8, "the option should visibly change these pixels"


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_blinn_differs_from_phong_as_predicted(renderer, target, sphere, shading):
    off = make_scene(model="phong", shading=shading)
    assert_option_matters(renderer, target, sphere, off, make_scene(model="blinn", shading=shading))


def test_infinite_viewer_as_predicted(renderer, target, sphere):
    off = make_scene(viewer="local")
    assert_option_matters(renderer, target, sphere, off, make_scene(viewer="infinite"))


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_shading_modes_as_predicted(gl_context, target, shading):
    # A coarse sphere, where per-vertex, per-face and per-fragment lighting differ the most.
    coarse = uv_sphere(5.0, stacks=8, slices=16)
    renderer = Renderer(make_scene(), meshes={SPHERE: coarse})
    sharp = replace(MATERIAL, shininess=60.0)  # a highlight between the vertices
    try:
        off, on = make_scene(material=sharp), make_scene(material=sharp, shading=shading)
        assert_option_matters(renderer, target, coarse, off, on, count=30)
    finally:
        renderer.delete()


def test_attenuation_as_predicted(renderer, target, sphere):
    on = make_scene((replace(LIGHT, attenuation=ATTENUATION),))
    assert_option_matters(renderer, target, sphere, make_scene(), on)


def test_attenuate_ambient_as_predicted(renderer, target, sphere):
    lights = (replace(LIGHT, ambient=(0.5, 0.5, 0.5), attenuation=ATTENUATION),)
    off = make_scene(lights)
    assert_option_matters(renderer, target, sphere, off, make_scene(lights, attenuate_ambient=True))


def test_global_ambient_as_predicted(renderer, target, sphere):
    on = make_scene(global_ambient=(0.4, 0.2, 0.1))
    assert_option_matters(renderer, target, sphere, make_scene(), on)


def test_emission_as_predicted(renderer, target, sphere):
    on = make_scene(material=replace(MATERIAL, emission=(0.3, 0.0, 0.1)))
    assert_option_matters(renderer, target, sphere, make_scene(), on)


def test_two_lights_as_predicted(renderer, target, sphere):
    second = Light("rim", diffuse=(0, 0, 1), specular=(0, 0, 1), position=(-8.0, -2.0, 5.0))
    assert_option_matters(renderer, target, sphere, make_scene(), make_scene((LIGHT, second)))


def test_disabled_light_is_left_out(renderer, target, sphere):
    second = Light("rim", diffuse=(0, 0, 1), specular=(0, 0, 1), position=(-8.0, -2.0, 5.0))
    disabled = make_scene((LIGHT, replace(second, enabled=False)))
    image = draw(renderer, target, disabled)
    assert renderer.key.num_lights == 1
    assert np.array_equal(image, draw(renderer, target, make_scene()))
    assert not np.array_equal(image, draw(renderer, target, make_scene((LIGHT, second))))


def test_shininess_limit_of_the_preset(renderer, target, sphere):
    # The fixed-function preset's limit is 128; any limit works the same way.
    shiny = replace(MATERIAL, shininess=60.0)
    limited = make_scene(material=shiny, shininess_limit=8.0)
    assert_option_matters(renderer, target, sphere, make_scene(material=shiny), limited)


def test_values_beyond_float32_are_uploaded_as_its_largest(renderer, target):
    # The format allows any finite value >= 0; 1e39 is finite but beyond float32, where a
    # plain cast makes it inf (and then inf * 0 = NaN in the shader).
    from pyglet import gl

    huge = (1e39, 1e39, 1e39)
    material = Material(ambient=huge, diffuse=huge, specular=huge, shininess=1e39, emission=huge)
    light = Light("key", diffuse=huge, specular=huge, ambient=huge,
                  attenuation=Attenuation(1e39, 1e39, 1e39), position=(6.0, 6.0, 10.0))  # fmt: skip
    scene = make_scene((light,), material, global_ambient=huge)
    draw(renderer, target, scene)
    assert renderer.scene is scene  # drawn as uploads.as_uploaded(scene) clips it
    lit = renderer.program
    names = ("u_ka", "u_kd", "u_ks", "u_ke", "u_shininess", "u_global_ambient",
             "u_lights[0].ambient", "u_lights[0].diffuse", "u_lights[0].specular",
             "u_lights[0].constant", "u_lights[0].linear", "u_lights[0].quadratic")  # fmt: skip
    scalars = ("u_shininess", "u_lights[0].constant", "u_lights[0].linear", "u_lights[0].quadratic")
    for name in names:
        assert lit.locations[name] >= 0, f"{name} is not used by the program"
        value = (gl.GLfloat * 3)()
        gl.glGetUniformfv(lit.program.id, lit.locations[name], value)
        count = 1 if name in scalars else 3
        assert list(value)[:count] == [FLOAT32_MAX] * count, name


def test_background_colour(renderer, target):
    image = draw(renderer, target, make_scene(background=(0.25, 0.5, 1.0)))
    for row, col in ((0, 0), (0, 64), (64, 0), (64, 64)):
        assert np.array_equal(image[row, col], [64, 128, 255])


def test_normals_go_through_the_normal_matrix(renderer, target, sphere):
    # Squashing the sphere along z (scale 1, 1, 0.5) changes its normals, not just its
    # points: the normal matrix (inverse transpose) keeps them perpendicular to the surface.
    squashed = Node("ball", shape=SPHERE, material=MATERIAL, scale=(1.0, 1.0, 0.5))
    scene = make_scene(node=squashed)
    image = draw(renderer, target, scene)
    # The centre ray meets the squashed pole (0, 0, 2.5) with normal (0, 0, 1) still.
    expected = hand_shade(np.array([0.0, 0, -17.5]), np.array([0.0, 0, 1]), scene, MATERIAL)
    assert np.abs(image[32, 32] - np.clip(expected, 0, 1) * 255).max() <= 1.0
    # Off the pole, a wrongly transformed normal (the model-view matrix itself) tilts less
    # towards the light than the true one: compare with the sphere's true normals there.
    col, row = 42, 26
    origin, direction = pixel_ray(scene, col, row)
    # Ray against the ellipsoid x^2 + y^2 + (2z)^2 = 25: scale z by 2 and solve the sphere.
    o, d = origin * [1, 1, 2], direction * [1, 1, 2]
    b, c = o @ d, o @ o - 25
    t = (-b - math.sqrt(b * b - (d @ d) * c)) / (d @ d)
    p = origin + t * direction  # world space, on the ellipsoid
    n = p * [1, 1, 4]  # gradient of x^2 + y^2 + 4 z^2
    expected = np.clip(hand_shade(p - [0, 0, 20], n, scene, MATERIAL), 0, 1) * 255
    assert np.abs(image[row, col] - expected).max() <= 3.0  # facets: 64 x 128 sphere


# ---- the scene graph, lights in world space ---------------------------------------------------


def test_lights_stay_put_when_the_object_spins(renderer, target, sphere):
    # Turning by 16 of the sphere's 128 slices maps the mesh onto itself, so with lights in
    # world space the picture cannot change; lights carried along would move the highlight.
    spin = Spin(axis=(0.0, 0.0, 1.0), speed=2 * math.pi * 16 / 128)
    spinning = make_scene(node=Node("ball", shape=SPHERE, material=MATERIAL, spin=spin))
    renderer.set_scene(spinning)
    target.draw(renderer, time=0.0)
    still = target.read().astype(float)
    target.draw(renderer, time=1.0)
    turned = target.read().astype(float)
    assert np.abs(still - turned).max() <= 1.0
    # Had the light turned with the object (45 degrees about z), it would be here:
    turned_light = rotate((0.0, 0.0, 1.0), math.pi / 4)[:3, :3] @ LIGHT.world_position()
    carried = replace(LIGHT, position=tuple(turned_light))
    assert np.abs(draw(renderer, target, make_scene((carried,))) - still).max() > 20


def test_spin_at_time_t_rotates_the_object(gl_context, target):
    egg = Egg(16)
    spin = Spin(axis=(0.0, 0.0, 1.0), speed=math.radians(90))  # 90 degrees per second
    lights = (replace(LIGHT, position=(0.0, 0.0, 20.0)),)

    def egg_scene(**node: object) -> Scene:
        return make_scene(lights, node=Node("egg", shape=egg, material=MATERIAL, **node))

    renderer = Renderer(egg_scene(spin=spin))
    try:
        target.draw(renderer, time=0.0)
        upright = target.read()
        target.draw(renderer, time=1.0)
        turned = target.read()
        rotated = draw(renderer, target, egg_scene(rotation=Rotation((0.0, 0.0, 1.0), math.pi / 2)))
    finally:
        renderer.delete()
    assert np.abs(turned.astype(float) - rotated).max() <= 1.0  # spin(t) = rotation(speed t)

    # The egg (y from 0 to 10, the object's origin at the image centre) stands in the upper
    # half at t = 0 and lies in the left half (rotated counter-clockwise) at t = 1.
    def lit(image: np.ndarray) -> np.ndarray:
        return image.sum(axis=2) > 0

    assert lit(upright)[:30].sum() > 100 and lit(upright)[36:].sum() == 0
    assert lit(turned)[:, :30].sum() > 100 and lit(turned)[:, 36:].sum() == 0
    # Rotating the picture back by 90 degrees gives the upright egg, up to the pixel grid.
    assert (lit(np.rot90(turned, -1)) != lit(upright)).sum() <= 20


def test_light_positions_override_the_scene(renderer, target):
    moved = (-4.0, 8.0, 6.0)
    expected = draw(renderer, target, make_scene((replace(LIGHT, position=moved),)))
    got = draw(renderer, target, make_scene(), light_positions={"key": moved})
    assert np.array_equal(got, expected)
    with pytest.raises(KeyError, match="nope"):
        renderer.draw(SIZE, light_positions={"nope": (0, 0, 0)})


def test_camera_override(renderer, target):
    camera = Camera(eye=(10.0, 5.0, 15.0), fov_y=math.radians(50))
    scene = make_scene()
    expected = draw(renderer, target, replace(scene, camera=camera))
    override = (camera.view_matrix(), camera.projection_matrix(1.0))
    assert np.array_equal(draw(renderer, target, scene, camera=override), expected)
    assert not np.array_equal(draw(renderer, target, scene), expected)


def test_polygon_modes_and_state_restored(gl_context, target):
    from pyglet import gl

    coarse = uv_sphere(5.0, stacks=8, slices=16)
    renderer = Renderer(make_scene(), meshes={SPHERE: coarse})
    try:
        images = [
            draw(renderer, target, make_scene(), polygon_mode=mode)
            for mode in ("fill", "line", "point")
        ]
    finally:
        renderer.delete()
    rows, cols = np.mgrid[:65, :65]
    disc = (rows - 32) ** 2 + (cols - 32) ** 2 <= 9**2  # inside the sphere's silhouette
    holes = [int((image.sum(axis=2) == 0)[disc].sum()) for image in images]
    drawn = [int((image.sum(axis=2) > 0)[disc].sum()) for image in images]
    assert holes[0] == 0 and holes[1] > 10 and holes[2] > holes[1]
    assert drawn[1] > 20 and drawn[2] > 0
    mode = (gl.GLint * 2)()
    gl.glGetIntegerv(gl.GL_POLYGON_MODE, mode)
    assert mode[0] == gl.GL_FILL
    assert not gl.glIsEnabled(gl.GL_DEPTH_TEST)


# ---- caches: programs by key, meshes by shape, uploads only once -----------------------------


def test_moving_a_light_uploads_no_vertex_data(renderer, target):
    renderer.set_scene(make_scene())
    uploads = renderer.upload_count
    for azimuth in np.linspace(0, 2 * math.pi, 5):
        position = (10 * math.cos(azimuth), 3.0, 10 * math.sin(azimuth))
        target.draw(renderer, light_positions={"key": position})
    renderer.set_scene(make_scene((replace(LIGHT, position=(1.0, 2.0, 3.0)),)))
    target.draw(renderer, time=2.0)
    assert renderer.upload_count == uploads


def test_meshes_uploaded_once_per_shape(gl_context, sphere):
    scene = make_scene()
    renderer = Renderer(scene, meshes={SPHERE: sphere})
    try:
        assert renderer.upload_count == 2  # one vertex buffer, one index buffer
        twice = Node("group", children=(
            Node("a", shape=SPHERE, material=MATERIAL, position=(-3.0, 0.0, 0.0)),
            Node("b", shape=SPHERE, material=MATERIAL, position=(3.0, 0.0, 0.0)),
        ))  # fmt: skip
        renderer.set_scene(make_scene(node=twice))
        assert renderer.upload_count == 2  # the same shape twice: the same buffers
        renderer.set_scene(make_scene(node=Node("egg", shape=Egg(8), material=MATERIAL)))
        assert renderer.upload_count == 4
    finally:
        renderer.delete()


def test_program_cache(gl_context, sphere):
    renderer = Renderer(make_scene(), meshes={SPHERE: sphere})
    try:
        first = renderer.program
        # Another light colour and position, another material: the same program.
        other = make_scene((replace(LIGHT, diffuse=(0.0, 1.0, 0.0), position=(1.0, 1.0, 9.0)),))
        renderer.set_scene(other)
        assert renderer.program is first and renderer.program_count == 1
        second = Light("rim", position=(-8.0, 0.0, 0.0))
        renderer.set_scene(make_scene((LIGHT, second)))
        assert renderer.program is not first and renderer.program_count == 2
        assert renderer.key.num_lights == 2
        renderer.set_scene(make_scene())
        assert renderer.program is first and renderer.program_count == 2
    finally:
        renderer.delete()


def test_a_shared_program_gets_each_scenes_light_values(gl_context, sphere, target):
    # The lights' values (all but the positions) are set once per scene in its program, which
    # keeps them between frames: a scene of the same key must still get its own.
    def alone(scene: Scene) -> np.ndarray:
        fresh = Renderer(scene, meshes={SPHERE: sphere})
        try:
            return draw(fresh, target, scene)
        finally:
            fresh.delete()

    red = make_scene((replace(LIGHT, diffuse=(1.0, 0.0, 0.0), ambient=(0.0, 0.2, 0.0)),))
    blue = make_scene((replace(LIGHT, diffuse=(0.0, 0.0, 1.0)),))
    expected = {"red": alone(red), "blue": alone(blue)}
    renderer = Renderer(red, meshes={SPHERE: sphere})
    try:
        for name, scene in (("red", red), ("blue", blue), ("red", red), ("blue", blue)):
            renderer.set_scene(scene)
            for _ in range(2):  # the second frame sets only the positions
                target.draw(renderer)
                assert np.array_equal(target.read(), expected[name]), name
        assert renderer.program_count == 1
    finally:
        renderer.delete()


def test_compile_error_names_the_chunk_with_numbered_lines(gl_context, sphere):
    from eggscene.shading.assemble import _chunk_file

    broken = _chunk_file("formula").replace(
        "vec3 color = m.ka * u_global_ambient;", "vec3 color = m.ka * u_no_such_uniform;"
    )
    fault = broken.split("\n").index("    vec3 color = m.ka * u_no_such_uniform;") + 1
    with pytest.raises(ShaderError) as error:
        Renderer(make_scene(), chunks={"formula": broken}, meshes={SPHERE: sphere})
    message = str(error.value)
    assert f"formula.glsl:{fault}:" in message
    assert "u_no_such_uniform" in message
    assert f"> {fault} |     vec3 color = m.ka * u_no_such_uniform;" in message
    assert f"  {fault - 1} | " in message and f"  {fault + 1} | " in message


def test_compile_error_in_the_geometry_stage_names_its_chunk(gl_context, sphere):
    from eggscene.shading.assemble import _chunk_file

    broken = _chunk_file("face_normal").replace("cross(scaled(b - a)", "cross(scaled(b - q)", 1)
    fault = next(i for i, line in enumerate(broken.split("\n"), 1) if "b - q" in line)
    with pytest.raises(ShaderError) as error:
        Renderer(
            make_scene(shading="flat"), chunks={"face_normal": broken}, meshes={SPHERE: sphere}
        )
    message = str(error.value)
    assert message.startswith("GLSL compile error in the geometry stage:")
    assert f"face_normal.glsl:{fault}:" in message
    assert f"> {fault} |     return safe_normalize(cross(scaled(b - q)" in message


# ---- back-face culling of closed meshes: faster, and no pixel changes -------------------------


def _culled_and_open(
    gl_context, target, camera: Camera, culled: int
) -> tuple[np.ndarray, np.ndarray]:
    """The same sphere drawn as a closed mesh (culled where exact) and as an open one;
    `culled`: how many draws the closed one is expected to cull."""
    from pyglet import gl

    closed = uv_sphere()
    opened = Mesh(closed.positions, closed.normals, closed.triangles, closed=False)
    closed = Mesh(closed.positions, closed.normals, closed.triangles, closed=True)
    scene = replace(make_scene(), camera=camera)
    images = []
    for mesh in (closed, opened):
        renderer = Renderer(scene, meshes={SPHERE: mesh})
        try:
            images.append(draw(renderer, target, scene))
            assert renderer.culled_draws == (culled if mesh.closed else 0)
        finally:
            renderer.delete()
    assert not gl.glIsEnabled(gl.GL_CULL_FACE), "draw restores the culling state"
    return images[0], images[1]


def test_culling_a_closed_mesh_seen_from_outside_changes_no_pixel(gl_context, target):
    culled, full = _culled_and_open(gl_context, target, Camera(eye=(3.0, 4.0, 20.0)), 1)
    assert (culled.sum(axis=2) > 0).mean() > 0.05
    assert np.array_equal(culled, full)


def test_no_culling_when_the_eye_is_inside_a_closed_mesh(gl_context, target):
    # From inside the sphere only back faces face the eye: culled, nothing would show.
    culled, full = _culled_and_open(gl_context, target, Camera(eye=(0.0, 0.0, 1.0)), 0)
    assert (full.sum(axis=2) > 0).mean() > 0.9
    assert np.array_equal(culled, full)


def test_plane_reach_and_the_outside_test():
    from eggscene.geometry.transform import perspective
    from eggscene.gl.renderer import _eye_outside, _plane_reach

    # 90 degrees, aspect 1: the near rectangle's corner is near * sqrt(3) from the eye, the
    # far one's far * sqrt(3).
    projection = perspective(math.pi / 2, 1.0, 2.0, 100.0)
    assert _plane_reach(projection) == pytest.approx(2 * math.sqrt(3))
    assert _plane_reach(projection, far=True) == pytest.approx(100 * math.sqrt(3))
    # P22 + 1 cancels as far / near grows (1e14: 1.2 % off); a known distance is exact
    wide = perspective(math.pi / 2, 1.0, 1e3, 1e17)
    assert _plane_reach(wide, far=True) == pytest.approx(1e17 * math.sqrt(3), rel=0.02)
    assert _plane_reach(wide, far=True, distance=1e17) == pytest.approx(1e17 * math.sqrt(3))
    bounds = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]])
    model = np.eye(4)
    model[:3, 3] = (10.0, 0.0, 0.0)  # the box spans x in [9, 11]
    assert _eye_outside(bounds, model, np.array([0.0, 0.0, 0.0]), margin=1.0)
    assert not _eye_outside(bounds, model, np.array([8.5, 0.0, 0.0]), margin=1.0)
    assert not _eye_outside(bounds, model, np.array([10.0, 0.0, 0.0]), margin=0.0)


# ---- a mirroring transform (negative scale) -------------------------------------------------


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_negative_scale_draws_as_the_mirrored_mesh(gl_context, target, shading):
    # scale (-1, 1, 1) reverses the winding on screen. Drawn through the node's matrix, the
    # closed sphere must look exactly as the same mirror applied to the mesh itself (points
    # and normals negated in x, triangles re-wound counter-clockwise) with no transform: not
    # culled away (the front faces are now the clockwise ones) and, with flat shading, lit
    # with the outward face normal, not from inside.
    base = uv_sphere()
    closed = Mesh(base.positions, base.normals, base.triangles, closed=True)
    flip = np.array([-1.0, 1.0, 1.0], dtype=np.float32)
    mirrored = Mesh(
        base.positions * flip, base.normals * flip, base.triangles[:, ::-1].copy(), closed=True
    )
    mirror_shape = StandIn("mirrored sphere", 64)
    through_node = make_scene(
        node=Node("ball", shape=SPHERE, material=MATERIAL, scale=(-1.0, 1.0, 1.0)),
        shading=shading,
    )
    in_mesh = make_scene(node=Node("ball", shape=mirror_shape, material=MATERIAL), shading=shading)
    renderer = Renderer(through_node, meshes={SPHERE: closed, mirror_shape: mirrored})
    try:
        got = draw(renderer, target, through_node)
        assert renderer.culled_draws == 1
        expected = draw(renderer, target, in_mesh)
    finally:
        renderer.delete()
    assert (expected.sum(axis=2) > 0).mean() > 0.05
    assert np.abs(got - expected).max() <= 1.0
