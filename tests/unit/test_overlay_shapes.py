"""eggscene.gl.overlay_shapes without a context: the markers' meshes and frames, where a
marker stands, Fig. 2's arrows and Fig. 5's arcs, asserted on their numbers."""

from __future__ import annotations

import math
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from eggscene.gl import overlay_shapes as shapes
from eggscene.scene import Light


def test_the_module_needs_no_gl():
    # Its point: the figures' maths runs, and is tested, without pyglet or a context.
    code = (
        "import sys, eggscene.gl.overlay_shapes; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'pyglet'))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)  # fmt: skip
    assert done.stdout.strip() == "[]"


@pytest.mark.parametrize("seed", range(3))
def test_a_markers_frame_is_a_rotation_onto_its_direction(seed):
    # Markers and Fig. 2's arrows are drawn along frame(direction)'s third column; the other
    # two must complete it to a right-handed rotation, also next to the helper axis's switch.
    rng = np.random.default_rng(seed)
    directions = rng.normal(size=(200, 3))
    edges = [(0, 1, 0), (0, -1, 0), (0, 0.9, 0.43589), (0, 0.8999, 0.436), (1, 0, 0)]
    directions = [*directions, *edges]
    for d in directions:
        d = np.asarray(d, dtype=np.float64) / np.linalg.norm(d)
        r = shapes.frame(d)
        np.testing.assert_allclose(r[:, 2], d, atol=1e-15)
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-14)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)


def test_the_markers_meshes_have_their_stated_sizes():
    octahedron = shapes.octahedron()
    assert octahedron.vertex_count == 6 and len(octahedron.triangles) == 8
    np.testing.assert_array_equal(np.linalg.norm(octahedron.positions, axis=1), 1.0)
    arrow = shapes.arrow().positions
    assert arrow[:, 2].min() == 0.0 and arrow[:, 2].max() == shapes.ARROW_LENGTH
    radii = np.hypot(arrow[:, 0], arrow[:, 1])
    assert radii.max() == pytest.approx(shapes.ARROW_HEAD, rel=1e-6)
    spot = shapes.spot_marker()
    assert spot.vertex_count > octahedron.vertex_count  # the octahedron and the cone
    cone = spot.positions[octahedron.vertex_count :]
    at_base = cone[np.isclose(cone[:, 2], shapes.CONE_LENGTH)]
    assert np.hypot(at_base[:, 0], at_base[:, 1]).max() == pytest.approx(shapes.CONE_RADIUS)
    # every triangle of the merged mesh indexes one of its own vertices, none degenerate
    assert spot.triangles.max() < spot.vertex_count
    assert all(len(set(t)) == 3 for t in spot.triangles.tolist())


def test_a_solid_closes_its_ends_at_single_points():
    mesh = shapes.solid([(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)], segments=8)
    assert mesh.vertex_count == 1 + 8 + 1
    assert len(mesh.triangles) == 2 * 8  # two fans; the empty halves of the quads dropped


def test_a_point_marker_is_at_the_light_and_grows_with_its_distance():
    light = Light("a", position=(0.0, 0.0, 2.0))
    eye = np.array([0.0, 0.0, 10.0])
    scale = shapes.marker_scale(math.radians(45))
    assert scale == pytest.approx(shapes.MARKER_SIZE * 2 * math.tan(math.radians(22.5)))
    center, rotation, size = shapes.placement(light, None, eye, scale, _no_sphere)
    np.testing.assert_array_equal(center, (0.0, 0.0, 2.0))
    np.testing.assert_array_equal(rotation, np.eye(3))
    assert size == pytest.approx(8 * scale)
    dragged = np.array([0.0, 0.0, 6.0])
    center, _, size = shapes.placement(light, dragged, eye, scale, _no_sphere)
    np.testing.assert_array_equal(center, dragged)
    assert size == pytest.approx(4 * scale)


def test_a_direction_only_light_is_an_arrow_ending_outside_the_scene():
    light = Light("sun", type="directional", position=None, direction=(0.0, -1.0, 0.0))
    middle, radius = np.array([1.0, 0.0, 0.0]), 2.0
    eye = np.array([0.0, 0.0, 30.0])
    center, rotation, size = shapes.placement(light, None, eye, 0.01,
                                              lambda: (middle, radius))  # fmt: skip
    np.testing.assert_allclose(rotation[:, 2], (0.0, -1.0, 0.0))
    tip = center + rotation[:, 2] * shapes.ARROW_LENGTH * size
    # on the side the light comes from (above), OUTSIDE scene radii from the middle
    np.testing.assert_allclose(tip, middle + (0.0, radius * shapes.OUTSIDE, 0.0))
    assert size == pytest.approx(0.01 * np.linalg.norm(tip - eye))


def _no_sphere() -> tuple[np.ndarray, float]:
    raise AssertionError("only a direction-only light needs the scene's sphere")


def test_a_markers_colour_is_its_lights_normalised_grey_or_dimmed():
    assert shapes.marker_color((0.5, 0.25, 0.0), True) == (1.0, 0.5, 0.0)
    assert shapes.marker_color((0.0, 0.0, 0.0), True) == (1.0, 1.0, 1.0)  # grey, normalised
    assert shapes.marker_color((0.2, 0.0, 0.0), False) == pytest.approx((1 / 3, 0.0, 0.0))


def test_normals_are_thinned_to_at_most_max_normals():
    assert shapes.normal_step(1) == 1
    assert shapes.normal_step(shapes.MAX_NORMALS) == 1
    assert shapes.normal_step(shapes.MAX_NORMALS + 1) == 2
    assert shapes.normal_step(10 * shapes.MAX_NORMALS) == 10


def _part(name: str, diffuse, to_light, reflected) -> SimpleNamespace:
    light = SimpleNamespace(name=name, diffuse=diffuse)
    return SimpleNamespace(light=light, to_light=np.array(to_light), reflected=np.array(reflected))


def test_fig2_has_n_v_and_per_light_l_and_r_without_zero_vectors():
    sample = SimpleNamespace(
        normal=(0.0, 1.0, 0.0), view=(0.0, 0.0, 1.0),
        lights=(_part("red", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 0.0)),),
    )  # fmt: skip
    arrows = shapes.fig2_arrows(sample, "phong")
    assert [label for label, _, _ in arrows] == ["N", "V", "L red"]  # R is zero: left out
    assert arrows[0][2] == shapes.FIG2_N and arrows[1][2] == shapes.FIG2_V
    assert arrows[2][2] == (1.0, 0.0, 0.0)
    sample.lights = (_part("red", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),)
    labels = {label: color for label, _, color in shapes.fig2_arrows(sample, "blinn")}
    assert labels["H red"] == (1.0, 0.5, 0.5)  # H for blinn, the light's hue paler


def test_fig2s_arrows_are_a_fixed_part_of_the_views_height():
    point, fov = np.zeros(3), math.radians(60)
    near = shapes.fig2_length(point, np.array([0.0, 0.0, 5.0]), fov)
    far = shapes.fig2_length(point, np.array([0.0, 0.0, 10.0]), fov)
    assert far == pytest.approx(2 * near)
    assert near == pytest.approx(shapes.FIG2_LENGTH * 2 * math.tan(fov / 2) * 5)


def _end(arc: shapes.Arc) -> np.ndarray:
    """The last point of `arc`, as the arc shader places it at t = 1."""
    center, radius, x, y, start, sweep = arc
    if sweep == 0.0:
        return center + radius * x
    a = start + sweep
    return center + radius * (math.cos(a) * x + math.sin(a) * y)


def test_fig5s_radii_and_arcs_end_at_the_foot_and_the_light():
    center, radius, azimuth, elevation = (1.0, 2.0, 3.0), 4.0, 0.7, 0.4
    zero, foot_radius, light_radius, az_arc, el_arc = shapes.fig5_angles(
        center, radius, azimuth, elevation
    )
    c = np.array(center)
    light = c + radius * np.array([math.cos(elevation) * math.cos(azimuth),
                                   math.sin(elevation),
                                   math.cos(elevation) * math.sin(azimuth)])  # fmt: skip
    foot = c + radius * np.array([math.cos(azimuth), 0.0, math.sin(azimuth)])
    np.testing.assert_allclose(_end(zero), c + (radius, 0.0, 0.0))
    np.testing.assert_allclose(_end(light_radius), light)
    np.testing.assert_allclose(_end(foot_radius), c + math.cos(elevation) * (foot - c))
    np.testing.assert_allclose(_end(az_arc), foot)  # the azimuth: from +x round to the foot
    np.testing.assert_allclose(_end(el_arc), light)  # the elevation: up from it to the light
    assert (az_arc[5], el_arc[5]) == (azimuth, elevation)


def test_fig5s_wireframe_lies_on_the_orbits_sphere():
    center, radius = np.array([0.5, -1.0, 2.0]), 3.0
    arcs = shapes.fig5_wireframe(center, radius)
    assert len(arcs) == shapes.SPHERE_LATITUDES + shapes.SPHERE_MERIDIANS
    for c, r, x, y, start, sweep in arcs:
        assert (start, sweep) == (0.0, 2 * math.pi)
        for a in np.linspace(0.0, 2 * math.pi, 7):
            p = c + r * (math.cos(a) * x + math.sin(a) * y)
            assert np.linalg.norm(p - center) == pytest.approx(radius)


def test_fig5s_labels_say_the_angles_in_degrees():
    (az, at_az), (el, at_el) = shapes.fig5_labels((0.0, 0.0, 0.0), 2.0, math.radians(-30),
                                                  math.radians(200))  # fmt: skip
    assert az == "az 330.0\N{DEGREE SIGN}"  # azimuth in [0, 360)
    assert el == "el -160.0\N{DEGREE SIGN}"  # elevation signed
    assert np.linalg.norm(at_az) == pytest.approx(shapes.ANGLE_LABEL * 2.0)
    assert np.linalg.norm(at_el) == pytest.approx(shapes.ANGLE_LABEL * 2.0)


def test_a_light_out_of_the_picture_has_its_marker_at_the_edge_on_its_side():
    from eggscene.scene.camera import Camera

    camera = Camera(eye=(0.0, 0.0, 17.0), target=(0.0, 0.0, 0.0), fov_y=math.radians(45.0))
    view, projection = camera.view_matrix(), camera.projection_matrix(1.0)

    def ndc(point):
        clip = projection @ view @ np.append(point, 1.0)
        return clip[:3] / clip[3]

    inside = np.array([1.0, 1.0, 0.0])
    assert np.array_equal(shapes.in_view(inside, view, projection), inside)
    for light in ([-8.4, 2.6, 4.8], [6.5, 8.5, 5.5], [-4.3, -5.9, 11.9], [0.0, 3.0, 30.0]):
        seen = shapes.in_view(np.array(light), view, projection)
        x, y, _ = ndc(seen)
        assert max(abs(x), abs(y)) == pytest.approx(0.92)  # just inside the edge
        eye_z = (view @ np.append(light, 1.0))[2]
        assert (view @ np.append(seen, 1.0))[2] == pytest.approx(-abs(eye_z))  # its depth
        if eye_z < 0:  # in front: on its own side of the picture
            lx, ly, _ = ndc(np.array(light))
            assert np.sign(x) == np.sign(lx) and np.sign(y) == np.sign(ly)
