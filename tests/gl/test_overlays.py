"""The overlays drawn headless over the lit sphere: markers where the lights are, in their
colour; normals sticking out of the silhouette, drawn from the renderer's own mesh (no
upload); the GL state left as it was."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from conftest import StandIn, uv_sphere

from eggscene.gl.headless import Offscreen
from eggscene.scene import Camera, Egg, Light, Lighting, Material, Node, Scene, Window
from eggscene.scene.light import Orbit, Spot

overlays = pytest.importorskip(
    "eggscene.gl.overlays", reason="pyglet's OpenGL (EGL) cannot be loaded here"
)
from eggscene.gl.renderer import Renderer  # noqa: E402 - after the skip: it imports pyglet.gl

SIZE = (96, 96)
SPHERE = StandIn("sphere", 16)  # drawn with a conftest mesh, never built
RED = Light("red", diffuse=(1.0, 0.0, 0.0), specular=(0.0, 0.0, 0.0), position=(0.0, 6.5, 6.0))


def scene() -> Scene:
    return Scene(
        title="overlays",
        window=Window(SIZE, (0.0, 0.0, 0.0)),
        camera=Camera(eye=(0.0, 0.0, 20.0)),
        lighting=Lighting(),
        objects=(Node("ball", shape=SPHERE, material=Material()),),
        lights=(RED,),
    )


@pytest.fixture
def drawn(gl_context):
    """(renderer, overlays, target, view, projection) with the sphere drawn into target."""
    from pyglet import gl

    s = scene()
    renderer = Renderer(s, meshes={SPHERE: uv_sphere(5.0, 16, 32)})
    layer = overlays.Overlays()
    target = Offscreen(SIZE)
    target.draw(renderer)
    gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
    gl.glViewport(0, 0, *SIZE)
    view, projection = s.camera.view_matrix(), s.camera.projection_matrix(1.0)
    try:
        yield renderer, layer, target, view, projection
    finally:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        target.close()
        layer.delete()
        renderer.delete()


def pixel_of(point: np.ndarray, view: np.ndarray, projection: np.ndarray) -> tuple[int, int]:
    """(row, column), top row first, of a world-space point."""
    clip = projection @ view @ np.append(point, 1.0)
    x, y = clip[:2] / clip[3]
    return int((1 - y) / 2 * SIZE[1]), int((x + 1) / 2 * SIZE[0])


def test_a_marker_is_drawn_at_the_light_in_its_colour(drawn):
    renderer, layer, target, view, projection = drawn
    before = target.read()
    layer.draw_markers(renderer.scene, {}, view, projection)
    image = target.read()
    row, col = pixel_of(np.array(RED.position), view, projection)
    assert before[row, col].tolist() == [0, 0, 0]
    assert image[row, col].tolist() == [255, 0, 0]
    moved = np.array([-6.0, -6.5, 6.0])
    layer.draw_markers(renderer.scene, {"red": moved}, view, projection)
    row, col = pixel_of(moved, view, projection)
    assert target.read()[row, col].tolist() == [255, 0, 0]


def test_normals_stick_out_of_the_silhouette_from_the_renderers_mesh(drawn):
    from tools.bench import UploadCounter

    renderer, layer, target, view, projection = drawn
    before = target.read()
    counter = UploadCounter()
    try:
        layer.draw_normals(renderer, 0.0, view, projection)
    finally:
        counter.close()
    assert counter.count == 0, "the normals are the renderer's mesh, uploaded once"
    image = target.read()
    outside = before.max(axis=2) == 0
    sticking_out = image.max(axis=2)[outside] > 0
    assert sticking_out.sum() > 20
    # coloured by world direction (n/2 + 1/2): those above the top point along +y (green)
    row, col = pixel_of(np.array([0.0, 5.3, 0.0]), view, projection)
    near = image[row - 1 : row + 2, col - 2 : col + 2].reshape(-1, 3).astype(int)
    r, g, b = near[np.argmax(near[:, 1])]
    assert g > 200 and g > max(r, b) + 40


def test_the_gl_state_is_left_as_it_was(drawn):
    from pyglet import gl

    renderer, layer, target, view, projection = drawn

    def state() -> tuple:
        values = []
        for name in (gl.GL_DEPTH_FUNC, gl.GL_CURRENT_PROGRAM, gl.GL_VERTEX_ARRAY_BINDING):
            value = gl.GLint()
            gl.glGetIntegerv(name, ctypes.byref(value))
            values.append(value.value)
        return (*values, gl.glIsEnabled(gl.GL_DEPTH_TEST))

    gl.glDepthFunc(gl.GL_GREATER)
    gl.glDisable(gl.GL_DEPTH_TEST)
    gl.glUseProgram(0)
    expected = state()
    layer.draw_markers(renderer.scene, {}, view, projection)
    layer.draw_normals(renderer, 0.0, view, projection)
    assert state() == expected
    gl.glDepthFunc(gl.GL_LESS)


# Markers by type, drawn alone over black at 128 x 128 (marker radius 0.025 * 128 = 3.2 px),
# the camera on +z 20 from the origin; each light green, so a marker's pixels are the green
# ones.
BIG = (128, 128)
GREEN = (0.0, 1.0, 0.0)
EGG = Node("egg", shape=Egg(8), material=Material(), position=(0.0, -5.0, 0.0))


def lights_scene(*lights: Light, objects: tuple[Node, ...] = ()) -> Scene:
    return Scene(title="markers", window=Window(BIG, (0.0, 0.0, 0.0)),
                 camera=Camera(eye=(0.0, 0.0, 20.0)), lighting=Lighting(), objects=objects,
                 lights=lights)  # fmt: skip


@pytest.fixture
def blank(gl_context):
    """draw(scene, positions) -> (mask (H, W) of the markers' pixels, view, projection)."""
    from pyglet import gl

    layer = overlays.Overlays()
    target = Offscreen(BIG)

    def draw(s: Scene, positions: dict | None = None) -> tuple[np.ndarray, ...]:
        view, projection = s.camera.view_matrix(), s.camera.projection_matrix(1.0)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        gl.glViewport(0, 0, *BIG)
        gl.glClearColor(0.0, 0.0, 0.0, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        layer.draw_markers(s, positions or {}, view, projection)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        image = target.read().astype(int)
        assert (image[..., 0] == 0).all() and (image[..., 2] == 0).all(), "green only"
        return image[..., 1] > 50, view, projection

    try:
        yield draw
    finally:
        target.close()
        layer.delete()


def at(point: object, view: np.ndarray, projection: np.ndarray) -> np.ndarray:
    """(row, column) as floats, top row first, of a world-space point on the BIG target."""
    clip = projection @ view @ np.append(np.asarray(point, dtype=np.float64), 1.0)
    x, y = clip[:2] / clip[3]
    return np.array([(1 - y) / 2 * BIG[1], (x + 1) / 2 * BIG[0]])


def near(mask: np.ndarray, pixel: np.ndarray, radius: int = 1) -> bool:
    """Whether a marker pixel is within `radius` of `pixel` (row, column)."""
    row, col = (int(c) for c in pixel)
    return bool(mask[row - radius : row + radius + 1, col - radius : col + radius + 1].any())


def sides(mask: np.ndarray, origin: np.ndarray, towards: np.ndarray, margin: float):
    """(ahead, behind): the marker pixels more than `margin` px from `origin` (row, column)
    along the screen direction to the pixel `towards`, and against it."""
    way = (towards - origin) / np.linalg.norm(towards - origin)
    rows, cols = np.nonzero(mask)
    t = (np.stack([rows + 0.5, cols + 0.5], axis=1) - origin) @ way
    return int((t > margin).sum()), int((t < -margin).sum())


def unit(v: object) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


@pytest.mark.parametrize("axis", [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.5)])
def test_a_spot_marker_is_at_the_spot_and_its_cone_opens_along_its_axis(blank, axis):
    here = np.array([1.0, 3.0, 0.0])
    spot = Light("lamp", diffuse=GREEN, position=tuple(here), type="spot",
                 spot=Spot(direction=axis, cutoff=0.3))  # fmt: skip
    mask, view, projection = blank(lights_scene(spot))
    origin = at(here, view, projection)
    assert near(mask, origin)
    ahead, behind = sides(mask, origin, at(here + unit(axis), view, projection), margin=4.5)
    assert ahead > 25, "the cone reaches about 4 marker radii (13 px) along the axis"
    assert behind == 0, "nothing of it beyond the octahedron on the other side"


def test_a_point_marker_is_the_same_on_every_side(blank):
    here = np.array([1.0, 3.0, 0.0])
    mask, view, projection = blank(lights_scene(Light("bulb", diffuse=GREEN, position=here)))
    origin = at(here, view, projection)
    assert near(mask, origin, radius=0)
    for way in ((1, 0, 0), (0, 1, 0)):
        ahead, behind = sides(mask, origin, at(here + way, view, projection), margin=1.0)
        assert ahead > 0 and behind > 0
    rows, cols = np.nonzero(mask)
    reach = np.hypot(rows + 0.5 - origin[0], cols + 0.5 - origin[1]).max()
    assert reach < 4.5, "an octahedron of radius 3.2 px, no cone or arrow"


def test_a_directional_orbit_light_points_from_its_orbit_point_to_the_centre(blank):
    orbit = Orbit(radius=8.0, azimuth=0.0, elevation=math.radians(30.0))
    sky = Light("sky", diffuse=GREEN, position=None, orbit=orbit, type="directional")
    mask, view, projection = blank(lights_scene(sky))
    here = orbit.position()  # (6.93, 4, 0)
    origin = at(here, view, projection)
    assert near(mask, origin)
    ahead, behind = sides(mask, origin, at((0.0, 0.0, 0.0), view, projection), margin=2.0)
    assert ahead > 25, "an arrow of about 5 marker radii (16 px) towards the centre"
    assert behind == 0


def test_a_directional_light_given_by_its_direction_is_an_arrow_into_the_scene(blank):
    sun = Light("sun", diffuse=GREEN, position=None, type="directional",
                direction=(-1.0, 0.0, 0.0))  # fmt: skip
    s = lights_scene(sun, objects=(EGG,))
    center, radius = overlays.scene_sphere(s)
    assert np.allclose(center, (0.0, 0.0, 0.0), atol=1e-6)  # the egg from y = -5 to 5
    assert 6.0 < radius < 7.5  # its box's half-diagonal, (3.4, 5, 3.4) coarsely
    mask, view, projection = blank(s)
    assert mask.sum() > 20, "drawn, though it has no position"
    rows, cols = np.nonzero(mask)
    assert cols.min() > at((radius, 0.0, 0.0), view, projection)[1], "outside the scene"
    assert abs(rows.mean() - at(center, view, projection)[0]) < 1.5, "on the side it comes from"
    heights = np.array([mask[:, c].sum() for c in range(cols.min(), cols.max() + 1)])
    widest = cols.min() + int(np.argmax(heights))
    assert widest < (cols.min() + cols.max()) / 2, "its head is the end towards the scene"


@pytest.mark.parametrize("target", [None, (-4.0, 0.0, 0.0)])
def test_a_dragged_spot_marker_moves_and_keeps_aiming_at_its_target(blank, target):
    orbit = Orbit(radius=8.0)  # at (8, 0, 0), around the origin
    spot = Light("lamp", diffuse=GREEN, position=None, orbit=orbit, type="spot",
                 spot=Spot(target=target, cutoff=0.3))  # fmt: skip
    s = lights_scene(spot)
    aim = np.zeros(3) if target is None else np.array(target)
    dragged = np.array([0.0, 8.0, 0.0])
    mask, view, projection = blank(s, {"lamp": dragged})
    origin = at(dragged, view, projection)
    assert near(mask, origin)
    assert not near(mask, at(orbit.position(), view, projection), radius=3)
    ahead, behind = sides(mask, origin, at(dragged + unit(aim - dragged), view, projection),
                          margin=4.5)  # fmt: skip
    assert ahead > 25 and behind == 0, "the cone turned to point at the target from there"


def test_markers_of_every_type_upload_nothing_per_frame(blank):
    from tools.bench import UploadCounter

    s = lights_scene(
        Light("bulb", diffuse=GREEN, position=(1.0, 3.0, 0.0)),
        Light("lamp", diffuse=GREEN, position=None, orbit=Orbit(radius=8.0), type="spot"),
        Light("sun", diffuse=GREEN, position=None, type="directional", direction=(0, -1, 0)),
        objects=(EGG,),
    )
    counter = UploadCounter()
    try:
        for dragged in ({}, {"lamp": np.array([0.0, 8.0, 0.0])}):
            blank(s, dragged)
    finally:
        counter.close()
    assert counter.count == 0, "each marker's shape is uploaded once, when the overlays start"


def test_fig5_draws_the_same_in_any_number_of_instanced_draws(drawn, monkeypatch):
    # Five orbits are 65 wireframe arcs, more than one draw's MAX_ARCS: the arcs are drawn
    # in chunks, and the chunking must not change a pixel (7 arcs a draw, against 48).
    renderer, layer, target, view, projection = drawn
    orbits = [((0.0, 0.0, 0.0), 6.0 + i, 0.3 * i, 0.2 * i - 0.4, (1.0, 0.2 * i, 0.5))
              for i in range(5)]  # fmt: skip
    target.draw(renderer)
    layer.draw_fig5(orbits, view, projection)
    whole = target.read()
    assert (whole.max(axis=2) > 0).sum() > 500
    monkeypatch.setattr(overlays, "MAX_ARCS", 7)
    target.draw(renderer)
    layer.draw_fig5(orbits, view, projection)
    assert np.array_equal(target.read(), whole)
    monkeypatch.setattr(overlays, "MAX_ARCS", 48)
    target.draw(renderer)
    assert not np.array_equal(target.read(), whole), "Fig. 5 drew something"


def test_markers_and_fig2_draw_the_same_instanced_as_one_draw_each(drawn, monkeypatch):
    # A run of markers of one shape, and Fig. 2's arrows, are one instanced draw a pass;
    # with MAX_MARKERS 1 each is a draw of its own, as before instancing: the same pixels.
    from eggscene.gl.overlay_shapes import FIG2_N, FIG2_V

    renderer, layer, target, view, projection = drawn
    s = lights_scene(
        Light("a", diffuse=GREEN, position=(1.0, 3.0, 0.0)),
        Light("b", diffuse=(1.0, 0.0, 1.0), position=(-4.0, 2.0, 5.0)),
        Light("lamp", diffuse=GREEN, position=None, orbit=Orbit(radius=8.0), type="spot"),
        Light("c", diffuse=(0.0, 0.0, 1.0), position=(0.0, -3.0, 7.0)),
        objects=(EGG,),
    )
    arrows = [("N", np.array([0.0, 0.0, 1.0]), FIG2_N), ("V", np.array([0.0, 0.6, 0.8]), FIG2_V),
              ("L a", np.array([0.6, 0.0, 0.8]), (1.0, 0.5, 0.0))]

    def picture() -> np.ndarray:
        target.draw(renderer)
        from pyglet import gl

        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        layer.draw_markers(s, {}, view, projection)
        layer.draw_fig2(np.array([0.0, 0.0, 5.0]), arrows, s.camera.fov_y, view, projection)
        return target.read()

    whole = picture()
    monkeypatch.setattr(overlays, "MAX_MARKERS", 1)
    assert np.array_equal(picture(), whole)
    target.draw(renderer)
    assert not np.array_equal(target.read(), whole), "the markers and arrows drew something"
