"""The overlays drawn headless over the lit sphere: markers where the lights are, in their
colour; normals sticking out of the silhouette, drawn from the renderer's own mesh (no
upload); the GL state left as it was."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from conftest import uv_sphere

from eggscene.gl.headless import Offscreen
from eggscene.scene import Camera, Light, Lighting, Material, Node, Scene, Shape, Window

overlays = pytest.importorskip(
    "eggscene.gl.overlays", reason="pyglet's OpenGL (EGL) cannot be loaded here"
)
from eggscene.gl.renderer import Renderer  # noqa: E402 - after the skip: it imports pyglet.gl

SIZE = (96, 96)
SPHERE = Shape("sphere", 16)  # drawn with a conftest mesh, never built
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
