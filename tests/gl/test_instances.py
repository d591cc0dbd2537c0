"""Runs of equal nodes drawn instanced (eggscene.gl.instances): the same pixels as one draw
per node, and one draw call per run, counted."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eggscene.gl.headless import Offscreen
from eggscene.scene import (
    Camera,
    Egg,
    Light,
    Lighting,
    Material,
    Node,
    Rotation,
    Scene,
    Spin,
    Teapot,
    Window,
)

Renderer = pytest.importorskip(
    "eggscene.gl.renderer", reason="pyglet's OpenGL (EGL) cannot be loaded here"
).Renderer

SIZE = (96, 96)
SHINY = Material(ambient=(0.2, 0.2, 0.2), diffuse=(0.8, 0.5, 0.3), specular=(1, 1, 1),
                 shininess=30.0)  # fmt: skip
RED = replace(SHINY, diffuse=(0.9, 0.1, 0.1))
LIGHT = Light("key", diffuse=(1, 1, 1), specular=(1, 1, 1), ambient=(0.1, 0.1, 0.1),
              position=(5.0, 6.0, 10.0))  # fmt: skip


def grid(count: int, shape: object = None, **node: object) -> tuple[Node, ...]:
    """`count` nodes on a grid in x, y, all equal but for their positions."""
    side = int(np.ceil(np.sqrt(count)))
    return tuple(
        Node(f"n{i}", shape=shape or Teapot(resolution=2), material=SHINY,
             position=(2.0 * (i % side) - side + 1, 2.0 * (i // side) - side + 1, 0.0),
             rotation=Rotation((1.0, 1.0, 0.0), 0.3 * i), **node)  # fmt: skip
        for i in range(count)
    )


def scene(objects: tuple[Node, ...], **lighting: object) -> Scene:
    return Scene(title="instances", window=Window(SIZE, (0.0, 0.0, 0.0)),
                 camera=Camera(eye=(0.0, 0.0, 14.0)), lighting=Lighting(**lighting),
                 objects=objects, lights=(LIGHT,))  # fmt: skip


def pictures(what: Scene, time: float = 0.0, **options: object) -> tuple[np.ndarray, ...]:
    """The frame drawn instanced and one draw per node, and the instanced renderer."""
    target = Offscreen(SIZE)
    out = []
    try:
        for instancing in (True, False):
            renderer = Renderer(what, instancing=instancing)
            target.draw(renderer, time=time, **options)
            out.append((target.read(), renderer.draw_calls))
            renderer.delete()
    finally:
        target.close()
    return out[0][0], out[1][0], out[0][1], out[1][1]


MIXED = (
    *grid(5),
    Node("mirrored", shape=Teapot(resolution=2), material=SHINY, position=(0.0, 0.0, 2.0),
         scale=(-1.0, 1.0, 1.0)),  # fmt: skip
    *grid(3),
    Node("red", shape=Teapot(resolution=2), material=RED, position=(1.0, -1.0, 3.0)),
    *grid(4, shape=Egg(8), scale=(0.2, 0.2, 0.2)),
)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("two_sided", [False, True])
def test_instanced_runs_draw_the_pixels_of_one_draw_per_node(gl_context, shading, two_sided):
    ours, per_node, calls, node_calls = pictures(
        scene(MIXED, shading=shading, two_sided=two_sided))
    assert node_calls == len(MIXED)
    assert calls == 5  # 5 teapots, the mirrored one, 3 teapots, the red one, 4 eggs
    assert ours.any()
    np.testing.assert_array_equal(ours, per_node)


def test_n_equal_nodes_are_one_draw_call(gl_context):
    for count in (2, 10, 100):
        renderer = Renderer(scene(grid(count)))
        target = Offscreen(SIZE)
        target.draw(renderer)
        assert renderer.draw_calls == 1
        target.close()
        renderer.delete()


def test_spinning_and_moved_nodes_stay_identical(gl_context):
    spinning = grid(6, spin=Spin((0.0, 1.0, 0.0), 1.0))
    for time in (0.0, 0.7):
        ours, per_node, calls, _ = pictures(scene(spinning), time=time)
        assert calls == 1
        np.testing.assert_array_equal(ours, per_node)
    ours, per_node, _, _ = pictures(scene(grid(6)), polygon_mode="line")
    np.testing.assert_array_equal(ours, per_node)


def test_a_still_frame_uploads_no_instances(gl_context):
    renderer = Renderer(scene(grid(20)))
    target = Offscreen(SIZE)
    try:
        target.draw(renderer)
        (instances,) = renderer._instances
        uploads = instances.upload_count
        for _ in range(3):
            target.draw(renderer)
        assert instances.upload_count == uploads == 1
    finally:
        target.close()
        renderer.delete()


def test_the_objects_matrices_are_each_nodes_own(gl_context):
    """The objects' matrices, taken for all nodes at once, are the floats each node's own
    products give (view @ model, its normal matrix), bit for bit."""
    from eggscene.geometry import transform

    what = scene(MIXED)
    renderer = Renderer(what)
    target = Offscreen(SIZE)
    try:
        target.draw(renderer)
        objects = [obj for batch in renderer._objects_cache[1] for obj in batch.objects]
        view = what.camera.view_matrix()
        for obj, item in zip(objects, what.draw_items(), strict=True):
            model_view = view @ item.model_matrix
            np.testing.assert_array_equal(obj.model_view, model_view.astype(np.float32))
            np.testing.assert_array_equal(
                obj.normal_matrix, transform.normal_matrix(model_view).astype(np.float32))
    finally:
        target.close()
        renderer.delete()
