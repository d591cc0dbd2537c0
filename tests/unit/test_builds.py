"""The keys' mesh builds off the UI thread (`app.builds`): submitting never waits, the
newest request wins, a request replaced while it builds is given up at its next shape and
never shown, a failure is a message, and the load's budget of vertices bounds what the keys
may ask for. Threads are driven by events, never by sleeps or times."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator

import numpy as np
import pytest

from eggscene.app.builds import (
    BuildFailed,
    BuildQueue,
    Built,
    Request,
    build_mesh,
    describe,
    over_budget,
)
from eggscene.app.live import Live
from eggscene.config.budget import MAX_VERTICES
from eggscene.config.loader import load_scene_text
from eggscene.scene.shapes.egg import Egg
from eggscene.scene.shapes.teapot import Teapot

SCENE = load_scene_text("lights: [{position: [0, 0, 10]}]\nobjects: [{shape: egg}]\n")


def _request(*shapes: object, steps: int = 1) -> Request:
    live = Live(steps=steps)
    return Request(live, SCENE, live.apply(SCENE), tuple(shapes))


def _wait(queue: BuildQueue, what: Callable[[], object]) -> object:
    """`what()` once it is not None, polling as the window does each frame (fails after 30 s
    without one: a hang, not a slow machine)."""
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        found = what()
        if found is not None:
            return found
        time.sleep(0.005)
    pytest.fail("nothing came")


class Gate:
    """A builder that records each shape and waits, before building it, until released."""

    def __init__(self) -> None:
        self.started: list[object] = []
        self.entered = threading.Semaphore(0)
        self.go = threading.Event()

    def __call__(self, shape: object) -> str:
        self.started.append(shape)
        self.entered.release()
        assert self.go.wait(30)
        return f"mesh of {shape}"


@pytest.fixture
def gate() -> Iterator[Gate]:
    g = Gate()
    yield g
    g.go.set()


def test_submitting_returns_at_once_and_the_result_comes_later(gate: Gate):
    queue = BuildQueue(gate)
    try:
        request = _request(Egg(2048))
        queue.submit(request)
        assert gate.entered.acquire(timeout=30)  # building in the thread now
        assert queue.poll() is None and queue.busy  # the window's frame goes on
        progress = queue.progress()
        assert progress is not None and progress.done == 0 and progress.request is request
        assert "building egg 2048: 0 of 1 meshes" in progress.text()
        gate.go.set()
        done = _wait(queue, queue.poll)
        assert isinstance(done, Built) and done.request is request
        assert dict(done.meshes) == {Egg(2048): "mesh of Egg(resolution=2048, normals='analytic')"}
        assert not queue.busy and queue.poll() is None  # once
    finally:
        queue.close()


def test_presses_while_building_coalesce_to_the_newest(gate: Gate):
    """+ pressed three times while the first mesh builds: the first request is given up
    after its shape in progress, the second never starts, and only the third is shown."""
    queue = BuildQueue(gate)
    try:
        first = _request(Egg(256), Teapot(16), steps=1)
        queue.submit(first)
        assert gate.entered.acquire(timeout=30)
        second, third = _request(Egg(512), steps=2), _request(Egg(1024), Teapot(64), steps=3)
        queue.submit(second)
        queue.submit(third)
        gate.go.set()
        done = _wait(queue, queue.poll)
        assert isinstance(done, Built) and done.request is third
        assert set(done.meshes) == {Egg(1024), Teapot(64)}
        # the first's second shape and the whole second request were never built
        assert gate.started == [Egg(256), Egg(1024), Teapot(64)]
        assert queue.poll() is None
    finally:
        queue.close()


def test_a_request_cancelled_while_building_is_never_shown(gate: Gate):
    queue = BuildQueue(gate)
    try:
        queue.submit(_request(Egg(256), Egg(512)))
        assert gate.entered.acquire(timeout=30)
        queue.cancel()  # the window drew a change at once (every mesh uploaded already)
        assert not queue.busy
        gate.go.set()
        later = _request(Egg(64))
        queue.submit(later)  # the thread is free again for the next
        done = _wait(queue, queue.poll)
        assert isinstance(done, Built) and done.request is later
        assert Egg(512) not in gate.started
    finally:
        queue.close()


def test_a_mesh_that_cannot_be_built_is_a_message_not_an_exception():
    def failing(shape: object) -> object:
        raise MemoryError("Unable to allocate 96.0 MiB")

    queue = BuildQueue(failing, background=False)
    request = _request(Egg(64), Teapot(8))
    queue.submit(request)
    queue.run_pending()
    done = queue.poll()
    assert isinstance(done, BuildFailed) and done.request is request
    assert done.message == "cannot build egg 64: MemoryError: Unable to allocate 96.0 MiB"


def test_the_real_builder_makes_the_renderers_float32_mesh():
    queue = BuildQueue(background=False)
    queue.submit(_request(Egg(8)))
    queue.run_pending()
    done = queue.poll()
    assert isinstance(done, Built)
    mesh = done.meshes[Egg(8)]
    assert mesh.positions.dtype == np.float32 and len(mesh.positions) == Egg(8).vertex_count()
    assert np.array_equal(mesh.positions, build_mesh(Egg(8)).positions)


def test_the_keys_are_bounded_by_the_loads_budget_of_vertices():
    """80 teapots of distinct sizes at resolution 16 load (0.7 M vertices); + twice (64:
    10.5 M) is over the budget that `check` applies, so the window refuses that step."""
    objects = "".join(f"  - {{shape: teapot, resolution: 16, size: {1 + k / 100}}}\n"
                      for k in range(80))  # fmt: skip
    scene = load_scene_text("lights: [{position: [0, 0, 10]}]\nobjects:\n" + objects)
    assert over_budget(scene) is None
    once = Live().resolution(scene, 2)
    assert over_budget(once.apply(scene)) is None
    twice = once.resolution(scene, 2).apply(scene)
    problem = over_budget(twice)
    assert problem is not None and f"over the budget of {MAX_VERTICES:,}" in problem
    assert "10,485,760 vertices" in problem


def test_describe_names_the_first_kinds_and_counts_the_rest():
    shapes = (Egg(64), Egg(64, "faceted"), Teapot(8), Teapot(16), Egg(128), Egg(4))
    assert describe(shapes) == "egg 64, teapot 8, teapot 16 and 2 more"
