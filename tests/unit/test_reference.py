"""The CPU reference: the formula against hand computation, the rasteriser against geometry."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from counted_work import lines_run

from eggscene.cpu import raster, reference
from eggscene.cpu.reference import EyeLight, shade
from eggscene.geometry.mesh import Mesh
from eggscene.scene import (
    Attenuation,
    Camera,
    Egg,
    Light,
    Lighting,
    Material,
    Node,
    Scene,
    Window,
)

EXERCISE_ATT = Attenuation(1.0, 0.05, 0.001)  # the exercise's 1 / (1 + 0.05 d + 0.001 d^2)
WHITE = (1.0, 1.0, 1.0)
NO_ATT = Attenuation()
BLACK = (0.0, 0.0, 0.0)
# A stand-in shape key: tests hand `render` their own meshes for it.
SHAPE = Egg(4)


def uv_sphere(segments: int, rings: int, radius: float = 1.0) -> Mesh:
    """A UV sphere around the origin, counter-clockwise seen from outside, exact normals."""
    theta = np.linspace(0, np.pi, rings + 1)  # from the north pole (+y)
    phi = np.linspace(0, 2 * np.pi, segments + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(t) * np.cos(p), np.cos(t), -np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    idx = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    tris = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
    return Mesh((n * radius).astype(np.float32), n.astype(np.float32), tris.astype(np.uint32))


def quad(half: float, normals: np.ndarray | None = None) -> Mesh:
    """A square in the z = 0 plane, facing +z, corners (+-half, +-half)."""
    positions = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]])
    if normals is None:
        normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    return Mesh(positions, np.asarray(normals, dtype=np.float64), np.array([[0, 1, 2], [0, 2, 3]]))


def eye_light(position, ambient=BLACK, diffuse=WHITE, specular=WHITE, att=NO_ATT):
    return EyeLight(np.asarray(position, dtype=np.float64), ambient, diffuse, specular, att)


def in_plane(angle_deg: float) -> np.ndarray:
    """The unit vector in the xz plane at `angle_deg` from +z towards +x."""
    a = math.radians(angle_deg)
    return np.array([math.sin(a), 0.0, math.cos(a)])


def one_point_scene(lighting: Lighting, material: Material, lights, mesh: Mesh, size=64):
    scene = Scene(
        "test",
        window=Window(size=(size, size)),
        camera=Camera(eye=(0, 0, 10), fov_y=math.radians(60)),
        lighting=lighting,
        objects=(Node("object", SHAPE, material),),
        lights=tuple(lights),
    )
    return reference.render_frame(scene, meshes={SHAPE: mesh})


# --- the formula ----------------------------------------------------------------------------


def test_point_under_light_gets_diffuse_times_attenuation_exactly():
    # d = 10 with the exercise's coefficients: att = 1 / (1 + 0.5 + 0.1) = 1 / 1.6.
    kd = (0.3, 0.5, 0.7)
    material = Material(ambient=BLACK, diffuse=kd, specular=BLACK)
    light = eye_light((0, 0, 0), diffuse=(1.0, 0.8, 0.6), att=EXERCISE_ATT)
    out = shade([[0, 0, -10]], [[0, 0, 1]], material, [light], Lighting())
    np.testing.assert_allclose(out[0], np.array(kd) * (1.0, 0.8, 0.6) / 1.6, rtol=1e-15)


def test_exercise_attenuation_at_distance_ten():
    assert reference.attenuation(EXERCISE_ATT, np.array([10.0]))[0] == pytest.approx(
        1 / 1.6, rel=1e-15)


def test_attenuation_floors_its_denominator_as_the_shader_does():
    # constant 0 and the light at the point: 1 / 1e-6, not inf (att * 0 stays 0, not NaN)
    att = reference.attenuation(Attenuation(0.0, 1.0, 0.0), np.array([0.0, 1e-9, 2.0]))
    np.testing.assert_array_equal(att, [1e6, 1e6, 0.5])


def test_mirror_configuration_gives_full_specular():
    # V = +z (infinite viewer), N at 45 degrees, L along +x: R = reflect(-L, N) = V, R.V = 1.
    material = Material(
        ambient=BLACK, diffuse=(0.2, 0.2, 0.2), specular=(0.5, 0.6, 0.7), shininess=80
    )
    p = np.array([[0.0, 0.0, -10.0]])
    light = eye_light(p[0] + [5, 0, 0], att=EXERCISE_ATT)
    lighting = Lighting(model="phong", viewer="infinite")
    out = shade(p, [in_plane(45)], material, [light], lighting)
    att = 1 / (1 + 0.05 * 5 + 0.001 * 25)
    expected = att * (0.2 * math.cos(math.radians(45)) + np.array([0.5, 0.6, 0.7]))
    np.testing.assert_allclose(out[0], expected, rtol=1e-12)


def test_mirror_with_local_viewer_uses_direction_to_the_eye():
    # The eye (origin) seen from p = (0, 0, -10) is along +z, as in the infinite case; moving
    # p sideways turns V and the highlight fades, while the infinite viewer keeps it.
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=50)
    n = in_plane(45)
    for viewer, expect_full in (("local", False), ("infinite", True)):
        p = np.array([[-4.0, 0.0, -10.0]])
        light = eye_light(p[0] + [5, 0, 0])
        out = shade(p, [n], material, [light], Lighting(viewer=viewer))
        v = np.array([4.0, 0, 10]) / math.hypot(4, 10) if viewer == "local" else [0, 0, 1]
        r_dot_v = float(np.dot([0, 0, 1], v))  # R = +z in both cases
        assert out[0, 0] == pytest.approx(r_dot_v**50, rel=1e-12)
        assert (out[0, 0] == pytest.approx(1.0)) == expect_full


def test_blinn_and_phong_differ_as_predicted():
    # In the xz plane with V at 0 degrees, N at 20 and L at 70: R sits at 2*20 - 70 = -30
    # degrees so R.V = cos 30, and H bisects L and V at 35 degrees so N.H = cos 15.
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=10)
    p = np.array([[0.0, 0.0, -10.0]])
    light = eye_light(p[0] + 3 * in_plane(70))
    n = [in_plane(20)]
    phong = shade(p, n, material, [light], Lighting(model="phong", viewer="infinite"))
    blinn = shade(p, n, material, [light], Lighting(model="blinn", viewer="infinite"))
    assert phong[0, 0] == pytest.approx(math.cos(math.radians(30)) ** 10, rel=1e-12)
    assert blinn[0, 0] == pytest.approx(math.cos(math.radians(15)) ** 10, rel=1e-12)
    assert blinn[0, 0] > phong[0, 0]


def test_shininess_zero_gives_factor_one_wherever_the_light_reaches():
    # N at 80 degrees, L at 60: N.L = cos 20 > 0 but R at 100 degrees faces away (R.V < 0).
    p = np.array([[0.0, 0.0, -10.0]])
    light = eye_light(p[0] + 2 * in_plane(60))
    ks = (0.25, 0.5, 0.75)
    flat = Material(ambient=BLACK, diffuse=BLACK, specular=ks, shininess=0)
    shiny = Material(ambient=BLACK, diffuse=BLACK, specular=ks, shininess=20)
    lighting = Lighting(viewer="infinite")
    np.testing.assert_allclose(shade(p, [in_plane(80)], flat, [light], lighting)[0], ks)
    np.testing.assert_array_equal(shade(p, [in_plane(80)], shiny, [light], lighting)[0], 0)
    # Light behind the surface (N.L < 0): no specular even with n = 0.
    np.testing.assert_array_equal(shade(p, [in_plane(-150)], flat, [light], lighting)[0], 0)


def test_light_behind_the_surface_leaves_only_ambient_and_emission():
    material = Material(
        ambient=(0.5, 0.5, 0.5),
        diffuse=WHITE,
        specular=WHITE,
        shininess=1,
        emission=(0.1, 0.0, 0.0),
    )
    light = eye_light((0, 0, -20), ambient=(0.2, 0.2, 0.2))
    out = shade(
        [[0, 0, -10]], [[0, 0, 1]], material, [light], Lighting(global_ambient=(0.1, 0.2, 0.3))
    )
    np.testing.assert_allclose(out[0], [0.1 + 0.05 + 0.1, 0.1 + 0.1, 0.15 + 0.1], rtol=1e-14)


def test_light_at_the_point_with_constant_zero_is_capped_not_nan():
    # att = 1 / (0 + 1 * 0) is infinite; the shader caps it at 1e6 (lights_pars.glsl) and
    # L = 0 there, so only the (attenuated) ambient term remains: no NaN, as on the GPU.
    light = eye_light((0.0, 0.0, -5.0), ambient=(1e-7, 1e-7, 1e-7), att=Attenuation(0.0, 1.0, 0.0))
    material = Material(ambient=WHITE, diffuse=WHITE, specular=WHITE, shininess=10)
    point, normal = np.array([[0.0, 0.0, -5.0]]), np.array([[0.0, 0.0, 1.0]])
    for attenuate_ambient, expected in ((False, 1e-7), (True, 0.1)):
        lighting = Lighting(attenuate_ambient=attenuate_ambient)
        color = shade(point, normal, material, [light], lighting)
        np.testing.assert_allclose(color, expected, rtol=1e-9)


def test_attenuate_ambient_scales_only_the_light_ambient():
    material = Material(ambient=(0.8, 0.8, 0.8), diffuse=BLACK, specular=BLACK)
    light = eye_light((0, 0, 0), ambient=(0.5, 0.5, 0.5), att=EXERCISE_ATT)
    args = ([[0, 0, -10]], [[0, 0, 1]], material, [light])
    plain = shade(*args, Lighting(global_ambient=(0.25, 0.25, 0.25)))
    attenuated = shade(*args, Lighting(global_ambient=(0.25, 0.25, 0.25), attenuate_ambient=True))
    np.testing.assert_allclose(plain[0], 0.8 * 0.25 + 0.8 * 0.5, rtol=1e-14)
    np.testing.assert_allclose(attenuated[0], 0.8 * 0.25 + 0.8 * 0.5 / 1.6, rtol=1e-14)


def test_lights_add_and_the_result_is_clamped():
    material = Material(ambient=BLACK, diffuse=WHITE, specular=BLACK)
    red, green = (
        eye_light((0, 0, 0), diffuse=(0.7, 0, 0)),
        eye_light((0, 0, 0), diffuse=(0, 0.4, 0)),
    )
    args = ([[0, 0, -10]], [[0, 0, 1]], material)
    np.testing.assert_allclose(shade(*args, [red, green], Lighting())[0], [0.7, 0.4, 0])
    np.testing.assert_allclose(shade(*args, [red, red], Lighting())[0], [1.0, 0, 0])
    np.testing.assert_allclose(shade(*args, [red, red], Lighting(), clamp=False)[0], [1.4, 0, 0])


def test_shininess_limit_applies():
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=500)
    p = np.array([[0.0, 0.0, -10.0]])
    light = eye_light(p[0] + 3 * in_plane(70))
    lighting = Lighting(model="blinn", viewer="infinite", shininess_limit=128)
    out = shade(p, [in_plane(20)], material, [light], lighting)
    assert out[0, 0] == pytest.approx(math.cos(math.radians(15)) ** 128, rel=1e-12)


def test_normals_are_renormalised_and_zero_normals_get_no_direct_light():
    material = Material(ambient=BLACK, diffuse=WHITE, specular=BLACK)
    light = eye_light((0, 0, 0))
    out = shade([[0, 0, -10], [0, 0, -10]], [[0, 0, 7], [0, 0, 0]], material, [light], Lighting())
    np.testing.assert_allclose(out, [[1, 1, 1], [0, 0, 0]])


def test_eye_lights_moves_enabled_lights_into_eye_space():
    camera = Camera(eye=(0, 0, 20))
    lights = [Light("a", position=(1, 2, 3)), Light("b", position=(0, 0, 0), enabled=False)]
    (only,) = reference.eye_lights(lights, camera.view_matrix())
    np.testing.assert_allclose(only.position, [1, 2, -17])


# --- the rasteriser -------------------------------------------------------------------------


def clip_square(x0, x1, y0, y1, z=0.0):
    """Two triangles covering an NDC rectangle at NDC depth z (w = 1)."""
    clip = np.array([[x0, y0, z, 1], [x1, y0, z, 1], [x1, y1, z, 1], [x0, y1, z, 1]], float)
    return clip, np.array([[0, 1, 2], [0, 2, 3]])


def test_aligned_square_covers_exactly_its_pixels():
    # NDC [-0.5, 0.5] at 64 pixels spans window x, y in [16, 48]: centres 16.5 .. 47.5.
    frags = raster.rasterize(*clip_square(-0.5, 0.5, -0.5, 0.5), (64, 64))
    xs, ys = frags.pixel % 64, frags.pixel // 64
    assert frags.pixel.size == 32 * 32
    assert (xs.min(), xs.max(), ys.min(), ys.max()) == (16, 47, 16, 47)
    assert frags.edge_distance.min() == pytest.approx(0.0)  # the shared diagonal
    np.testing.assert_allclose(frags.weights.sum(axis=1), 1.0)


def test_subpixel_bits_put_the_vertices_on_the_rasteriser_s_grid():
    # window x 16.03 .. 47.97: exact, the centre 16.5 is 0.47 px inside; on a 1/16 grid the
    # edges move to 16.0 and 48.0, and the weights at a centre follow the snapped corners
    x0, x1 = 16.03 / 32 - 1, 47.97 / 32 - 1
    clip = clip_square(x0, x1, x0, x1)
    exact = raster.rasterize(*clip, (64, 64))
    snapped = raster.rasterize(*clip, (64, 64), subpixel_bits=4)
    assert exact.pixel.size == snapped.pixel.size == 32 * 32
    bottom = np.flatnonzero(exact.pixel == 16 * 64 + 17)[0]  # pixel (17, 16): nearest the bottom
    assert exact.edge_distance[bottom] == pytest.approx(0.47)
    assert snapped.edge_distance[bottom] == pytest.approx(0.5)
    coarse = raster.rasterize(*clip, (64, 64), subpixel_bits=1)  # 16.03 -> 16.0, 47.97 -> 48.0
    assert coarse.edge_distance[bottom] == pytest.approx(0.5)


@pytest.mark.parametrize("angle", [0.1, 0.5, 1.0])
def test_rotated_square_area_within_a_perimeter_of_pixels(angle):
    size, side = 80, 0.9  # side in NDC
    c, s = math.cos(angle), math.sin(angle)
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * side / 2 @ [[c, s], [-s, c]]
    clip = np.column_stack([corners + [0.03, -0.02], np.zeros(4), np.ones(4)])
    frags = raster.rasterize(clip, np.array([[0, 1, 2], [0, 2, 3]]), (size, size))
    side_px = side * size / 2
    assert abs(frags.pixel.size - side_px**2) <= 4 * side_px


def test_sphere_silhouette_area_matches_projection():
    radius, distance, fov = 3.0, 12.0, math.radians(50)
    size = 128
    frame = reference.render_frame(
        Scene(
            "sphere",
            window=Window(size=(size, size)),
            camera=Camera(eye=(0, 0, distance), fov_y=fov),
            objects=(Node("ball", SHAPE, Material()),),
            lights=(Light("l"),),
        ),
        meshes={SHAPE: uv_sphere(128, 64, radius)},
    )
    # The silhouette is the cone tangent to the sphere: half-angle asin(r / D).
    focal = size / 2 / math.tan(fov / 2)  # pixels
    disc = focal * math.tan(math.asin(radius / distance))
    assert abs(frame.covered.sum() - math.pi * disc**2) <= 2 * math.pi * disc
    # Centred: the mask is symmetric under flips up to the edge pixels.
    assert (
        abs(int(frame.covered[:, : size // 2].sum()) - int(frame.covered[:, size // 2 :].sum()))
        <= 2 * disc
    )


@pytest.mark.parametrize("near_first", [True, False])
def test_depth_test_keeps_the_nearer_triangle_whatever_the_order(near_first):
    near_clip, tris = clip_square(-0.6, 0.2, -0.6, 0.2, z=-0.2)
    far_clip, _ = clip_square(-0.2, 0.6, -0.2, 0.6, z=0.4)
    clips = [near_clip, far_clip] if near_first else [far_clip, near_clip]
    frags = raster.rasterize(np.concatenate(clips), np.concatenate([tris, tris + 4]), (40, 40))
    near_ids = {0, 1} if near_first else {2, 3}
    # A pixel inside both squares: window (16.5, 16.5) is NDC (-0.175, -0.175).
    pixel = 16 * 40 + 16
    k = np.flatnonzero(frags.pixel == pixel)[0]
    assert frags.triangle[k] in near_ids
    assert frags.depth[k] == pytest.approx((1 - 0.2) / 2)
    # Only the near square's pixels at its depth, and the far one's where it shows.
    assert np.all(frags.depth[np.isin(frags.triangle, list(near_ids))] == pytest.approx(0.4))


def test_equal_depth_goes_to_the_triangle_drawn_first():
    a, tris = clip_square(-0.5, 0.5, -0.5, 0.5)
    frags = raster.rasterize(np.concatenate([a, a]), np.concatenate([tris, tris + 4]), (32, 32))
    assert set(frags.triangle.tolist()) == {0, 1}


def test_fragments_outside_the_depth_range_are_clipped():
    # A square that crosses the far plane (NDC z from 0 to 2 across x): only its near half stays.
    clip = np.array([[-1, -1, 0, 1], [1, -1, 2, 1], [1, 1, 2, 1], [-1, 1, 0, 1]], float)
    frags = raster.rasterize(clip, np.array([[0, 1, 2], [0, 2, 3]]), (20, 20))
    assert set((frags.pixel % 20).tolist()) == set(range(10))


def test_interpolation_is_perspective_correct():
    # A plane receding in depth: each fragment's interpolated eye point must lie on the ray
    # through its pixel centre; screen-linear interpolation would miss by pixels.
    camera = Camera(eye=(0, 0, 0), target=(0, 0, -1), fov_y=math.radians(60), near=0.5)
    eye = np.array([[-2, -1, -2], [2, -1, -2], [2, -1, -30], [-2, -1, -30]], float)
    proj = camera.projection_matrix(1.0)
    clip = np.column_stack([eye, np.ones(4)]) @ proj.T
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    size = (48, 48)
    frags = raster.rasterize(clip, tris, size)
    point = np.einsum("fi,fij->fj", frags.weights, eye[tris[frags.triangle]])
    win = raster.to_window(np.column_stack([point, np.ones(len(point))]) @ proj.T, size)
    np.testing.assert_allclose(win[:, 0], frags.pixel % 48 + 0.5, atol=1e-9)
    np.testing.assert_allclose(win[:, 1], frags.pixel // 48 + 0.5, atol=1e-9)
    np.testing.assert_allclose(point[:, 1], -1.0, atol=1e-12)


def test_render_is_vectorised_its_python_lines_do_not_grow_with_the_triangles():
    """8,192 triangles run no more lines of eggscene than 512 (measured 555 for both): no
    Python loop per triangle or fragment (the time is not asserted: it was < 2 s)."""
    frames = []

    def draw(mesh: Mesh) -> None:
        lighting = Lighting(shading="phong")
        frames.append(one_point_scene(lighting, Material(), [Light("l")], mesh, size=128))

    counts = []
    for segments, triangles in ((16, 512), (64, 8192)):
        mesh = uv_sphere(segments, segments, 5.0)
        assert mesh.triangle_count == triangles
        counts.append(lines_run(lambda mesh=mesh: draw(mesh)))
    assert frames[-1].covered.sum() > 1000
    assert counts[1] <= counts[0] * 1.1 + 20 and counts[1] < 8192 / 4, counts


# --- rendering: shading modes and masks -----------------------------------------------------

SHINY = Material(ambient=BLACK, diffuse=(0.3, 0.3, 0.3), specular=WHITE, shininess=100)
# A light just in front of the quad's centre: the highlight lies between the vertices.
NEAR_LIGHT = Light("near", position=(0, 0, 3))


def test_phong_shading_finds_the_highlight_gouraud_misses_it():
    mesh = quad(4.0)
    phong = one_point_scene(Lighting(shading="phong"), SHINY, [NEAR_LIGHT], mesh)
    gouraud = one_point_scene(Lighting(shading="gouraud"), SHINY, [NEAR_LIGHT], mesh)
    centre = (32, 32)
    assert phong.color[centre][0] > 0.99
    assert gouraud.color[centre][0] < 0.2
    # The corners agree: there both interpolate the same thing.
    corner_pixel = (phong.covered.nonzero()[0].min() + 1, phong.covered.nonzero()[1].min() + 1)
    np.testing.assert_allclose(phong.color[corner_pixel], gouraud.color[corner_pixel], atol=0.02)


def test_flat_shading_is_one_colour_per_triangle_at_its_centroid():
    # Vertex normals tilted away from the light; the geometric normal (+z) faces it. Every
    # pixel of each of the quad's two triangles gets the formula at the triangle's centroid
    # with that face normal: the vertex normals play no part.
    tilted = quad(4.0, np.tile(in_plane(80), (4, 1)))
    frame = one_point_scene(Lighting(shading="flat"), SHINY, [NEAR_LIGHT], tilted)
    view = Camera(eye=(0, 0, 10)).view_matrix()
    corners = tilted.positions[tilted.triangles] @ view[:3, :3].T + view[:3, 3]  # (2, 3, 3) eye
    lights = reference.eye_lights([NEAR_LIGHT], view)
    expected = shade(corners.mean(axis=1), [(0, 0, 1)] * 2, SHINY, lights, Lighting())
    for t in (0, 1):
        mine = frame.triangle == t
        assert mine.sum() > 100
        np.testing.assert_allclose(frame.color[mine], expected[t][None].repeat(mine.sum(), 0))
    true = one_point_scene(Lighting(shading="flat"), SHINY, [NEAR_LIGHT], quad(4.0))
    np.testing.assert_array_equal(frame.color, true.color)
    # Not per fragment: the highlight under the light, between the centroids, is missed.
    phong = one_point_scene(Lighting(shading="phong"), SHINY, [NEAR_LIGHT], quad(4.0))
    assert phong.color[32, 32, 0] > 0.99 and frame.color[32, 32, 0] < 0.5


def test_flat_shading_under_a_mirroring_transform_keeps_the_outward_face_normal():
    # scale (-1, 1, 1) reverses the triangles' winding in eye space; the face normal must
    # still be the object's outward one, as with the mirror applied to the mesh itself.
    mesh = quad(4.0)
    flip = np.array([-1.0, 1.0, 1.0])
    mirrored = Mesh(mesh.positions * flip, mesh.normals * flip, mesh.triangles[:, ::-1].copy())
    lighting = Lighting(shading="flat")

    def frame(node: Node, shape_mesh: Mesh) -> reference.Frame:
        scene = Scene(
            "test",
            window=Window(size=(64, 64)),
            camera=Camera(eye=(0, 0, 10), fov_y=math.radians(60)),
            lighting=lighting,
            objects=(node,),
            lights=(Light("key", position=(3.0, 2.0, 6.0)),),
        )
        return reference.render_frame(scene, meshes={SHAPE: shape_mesh})

    through_node = frame(Node("object", SHAPE, SHINY, scale=(-1.0, 1.0, 1.0)), mesh)
    in_mesh = frame(Node("object", SHAPE, SHINY), mirrored)
    both = through_node.interior & in_mesh.interior
    assert both.sum() > 100 and in_mesh.color[both].max() > 0.5
    np.testing.assert_allclose(through_node.color[both], in_mesh.color[both], atol=1e-12)


def test_gouraud_clamps_each_vertex_before_interpolating():
    # Left vertices face the light and are over-exposed (kd = 3 clamps to 1); right ones face
    # away (0). Halfway the colour is 0.5; clamping after interpolation would give 1.
    normals = np.array([[0, 0, 1], in_plane(150), in_plane(150), [0, 0, 1]])
    material = Material(ambient=BLACK, diffuse=(3, 3, 3), specular=BLACK)
    light = Light("far", position=(0, 0, 1000))
    frame = one_point_scene(Lighting(shading="gouraud"), material, [light], quad(4.0, normals))
    row = frame.color[32, :, 0][frame.covered[32]]
    assert row[0] > 0.95 and row[-1] < 0.05
    middle = row[len(row) // 2 - 1 : len(row) // 2 + 1].mean()
    assert middle == pytest.approx(0.5, abs=0.03)


def test_unclamped_frames_keep_colours_above_one():
    # As `headless.render_float(clamp=False)`: no clamp at the fragment, nor at the vertices.
    normals = np.array([[0, 0, 1], in_plane(150), in_plane(150), [0, 0, 1]])
    material = Material(ambient=BLACK, diffuse=(3, 3, 3), specular=BLACK)
    light = Light("far", position=(0, 0, 1000))
    mesh = quad(4.0, normals)
    scene = Scene(
        "test",
        window=Window(size=(64, 64)),
        camera=Camera(eye=(0, 0, 10), fov_y=math.radians(60)),
        lighting=Lighting(shading="gouraud"),
        objects=(Node("object", SHAPE, material),),
        lights=(light,),
    )
    gouraud = reference.render_frame(scene, meshes={SHAPE: mesh}, clamp=False)
    row = gouraud.color[32, :, 0][gouraud.covered[32]]
    assert row[0] > 2.9 and row[-1] < 0.15
    middle = row[len(row) // 2 - 1 : len(row) // 2 + 1].mean()
    assert middle == pytest.approx(1.5, abs=0.1)  # halfway between 3 and 0, not 0.5

    for shading in ("phong", "flat"):
        lit = dataclasses.replace(scene, lighting=Lighting(shading=shading))
        flat_quad = {SHAPE: quad(4.0)}
        unclamped = reference.render(lit, meshes=flat_quad, clamp=False)
        clamped = reference.render_frame(lit, meshes=flat_quad)
        inside = clamped.interior
        assert inside.sum() > 100
        assert unclamped[inside].min() > 2.9, shading  # 3 N.L, N.L ~ 1 under a far light
        np.testing.assert_array_equal(np.clip(unclamped, 0, 1), clamped.color)


def test_uncovered_pixels_show_the_background():
    scene = Scene("bg", window=Window(size=(16, 16), background=(0.1, 0.2, 0.3)))
    image = reference.render(scene)
    assert image.shape == (16, 16, 3)
    np.testing.assert_allclose(image, np.broadcast_to([0.1, 0.2, 0.3], (16, 16, 3)))


def test_image_is_top_row_first():
    # A light high above lights the top of the sphere: the brighter half is the upper rows.
    mesh = uv_sphere(48, 24, 3.0)
    frame = one_point_scene(
        Lighting(), Material(specular=BLACK), [Light("up", position=(0, 50, 0))], mesh
    )
    lum = frame.color.sum(axis=2)
    assert lum[:32][frame.covered[:32]].mean() > lum[32:][frame.covered[32:]].mean() + 0.2


def test_interior_excludes_silhouettes_and_self_occlusion():
    # One mesh: a small sphere in front of a big one. Pixels whose 3x3 window sees both are on
    # a depth discontinuity of the same object and must not count as interior.
    big, small = uv_sphere(64, 32, 3.0), uv_sphere(48, 24, 1.0)
    positions = np.concatenate([big.positions, small.positions + np.float32([1.0, 0.5, 4.0])])
    mesh = Mesh(
        positions,
        np.concatenate([big.normals, small.normals]),
        np.concatenate([big.triangles, small.triangles + big.vertex_count]),
    )
    frame = one_point_scene(Lighting(), Material(), [Light("l")], mesh, size=96)
    on_small = (frame.triangle >= big.triangle_count) & frame.covered
    padded = np.pad(on_small, 1)
    h, w = on_small.shape
    sees_small = np.zeros_like(on_small)
    sees_big = np.zeros_like(on_small)
    for dy in range(3):
        for dx in range(3):
            window = padded[dy : dy + h, dx : dx + w]
            sees_small |= window
            sees_big |= ~window & np.pad(frame.covered, 1)[dy : dy + h, dx : dx + w]
    mixed = sees_small & sees_big
    assert mixed.sum() > 20
    assert not (frame.interior & mixed).any()
    assert frame.interior.sum() > 0.5 * frame.covered.sum()
    # Every interior pixel has its whole 3x3 neighbourhood covered.
    cov = np.pad(frame.covered, 1)
    for dy in range(3):
        for dx in range(3):
            assert cov[dy : dy + h, dx : dx + w][frame.interior].all()


def test_chunked_rasterisation_gives_the_same_fragments(monkeypatch):
    # Small chunks force the depth test across chunks (draw order, strict less) to decide.
    mesh = uv_sphere(32, 16, 3.0)
    camera = Camera(eye=(0.5, 1.0, 9.0))
    mv = camera.view_matrix()
    eye = mesh.positions.astype(np.float64) @ mv[:3, :3].T + mv[:3, 3]
    clip = np.column_stack([eye, np.ones(len(eye))]) @ camera.projection_matrix(1.0).T
    whole = raster.rasterize(clip, mesh.triangles, (64, 64))
    monkeypatch.setattr(raster, "CHUNK_CANDIDATES", 50)
    chunked = raster.rasterize(clip, mesh.triangles, (64, 64))
    np.testing.assert_array_equal(chunked.pixel, whole.pixel)
    np.testing.assert_array_equal(chunked.triangle, whole.triangle)
    np.testing.assert_allclose(chunked.weights, whole.weights)


@pytest.mark.parametrize(
    "window", [(20, 30, 29, 39), (0, 0, 7, 7), (57, 60, 64, 64), (-5, 50, 3, 80), (0, 0, 64, 64)]
)
def test_a_window_rasterises_its_pixels_as_the_whole_viewport_does(window):
    # explain rasterises only the pixels around the one it explains: each of them must get
    # the whole frame's fragment (a pixel's depth test sees only its own candidates).
    mesh = uv_sphere(32, 16, 3.0)
    camera = Camera(eye=(0.5, 1.0, 4.5))  # the sphere fills the view, corners too
    mv = camera.view_matrix()
    eye = mesh.positions.astype(np.float64) @ mv[:3, :3].T + mv[:3, 3]
    clip = np.column_stack([eye, np.ones(len(eye))]) @ camera.projection_matrix(1.0).T
    whole = raster.rasterize(clip, mesh.triangles, (64, 64))
    part = raster.rasterize(clip, mesh.triangles, (64, 64), window)
    x0, y0, x1, y1 = window
    px, py = whole.pixel % 64, whole.pixel // 64
    inside = (px >= x0) & (px < x1) & (py >= y0) & (py < y1)
    assert inside.sum() > 0
    np.testing.assert_array_equal(part.pixel, whole.pixel[inside])
    np.testing.assert_array_equal(part.triangle, whole.triangle[inside])
    np.testing.assert_array_equal(part.weights, whole.weights[inside])
    np.testing.assert_array_equal(part.depth, whole.depth[inside])
    np.testing.assert_array_equal(part.edge_distance, whole.edge_distance[inside])


# --- directional and spot lights -----------------------------------------------------------


def test_a_directional_light_has_no_distance_and_no_attenuation():
    sun = Light("sun", type="directional", position=None, direction=(0, 0, -1))
    (eye,) = reference.eye_lights([sun], Camera(eye=(0, 0, 20)).view_matrix())
    assert eye.w == 0 and np.allclose(eye.position, [0, 0, 1])  # towards it, eye space
    m = Material(ambient=(0, 0, 0), diffuse=(1, 1, 1), specular=(0, 0, 0))
    far = shade([[0, 0, -1e6], [5, 5, -3]], [[0, 0, 1], [0, 0, 1]], m, [eye], Lighting())
    np.testing.assert_allclose(far, 1.0)


def test_the_spot_factor_is_opengls():
    def factor(cutoff_deg, exponent, c):
        light = reference.EyeLight(np.zeros(3), (0, 0, 0), (1, 1, 1), (0, 0, 0), Attenuation(),
                                   spot_direction=np.array([0.0, 0.0, -1.0]),
                                   cutoff=np.radians(cutoff_deg), exponent=exponent)  # fmt: skip
        l_dir = np.array([[0.0, np.sqrt(1 - c * c), c]])  # -L.D = c
        return float(reference.spot_factor(light, l_dir)[0])

    assert factor(30, 2, np.cos(np.radians(29))) == pytest.approx(np.cos(np.radians(29)) ** 2)
    assert factor(30, 2, np.cos(np.radians(31))) == 0.0
    assert factor(90, 0, 1e-3) == 1.0 and factor(90, 0, 0.0) == 0.0  # 6e-17 > 0: outside
    assert factor(0, 5, 1.0) == 1.0 and factor(0, 5, 0.999) == 0.0
    assert factor(180, 128, -1.0) == 1.0  # no cone



def test_the_spot_factor_multiplies_the_ambient_term_too():
    from eggscene.scene.light import Spot

    aimed_away = Light("lamp", type="spot", position=(0, 0, 10), ambient=(0.5, 0.5, 0.5),
                       spot=Spot(direction=(0, 0, 1), cutoff=np.radians(10)))  # fmt: skip
    lights = reference.eye_lights([aimed_away], Camera(eye=(0, 0, 20)).view_matrix())
    m = Material(ambient=(1, 1, 1), diffuse=(1, 1, 1), specular=(1, 1, 1))
    out = shade([[0, 0, -20]], [[0, 0, 1]], m, lights, Lighting())
    np.testing.assert_allclose(out, 0.0)
