"""Live reload: change detection by polling, and the last good scene kept on a bad file."""

from __future__ import annotations

import os
import shutil
import threading
import time
from pathlib import Path

import pytest

from eggscene.app.reload import Failed, FileWatcher, Reloaded, SceneReloader
from eggscene.config.loader import load_scene

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "two_lights.yaml"


class Clock:
    """A monotonic clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now

    def tick(self, seconds: float = 0.3) -> None:
        self.now += seconds


@pytest.fixture
def clock() -> Clock:
    return Clock()


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    path = tmp_path / "two_lights.yaml"
    shutil.copy(SCENE, path)
    return path


def test_no_change_no_reload(scene_file: Path, clock: Clock):
    watcher = FileWatcher(scene_file, clock=clock)
    for _ in range(5):
        clock.tick()
        assert not watcher.changed()


def test_a_change_is_seen_once_and_not_before_the_interval(scene_file: Path, clock: Clock):
    watcher = FileWatcher(scene_file, interval=0.25, clock=clock)
    scene_file.write_text(scene_file.read_text() + "\n# edited\n")
    clock.tick(0.1)
    assert not watcher.changed()  # polled at most every 0.25 s
    clock.tick(0.2)
    assert watcher.changed()
    clock.tick()
    assert not watcher.changed()


def test_touching_without_changing_is_not_a_change(scene_file: Path, clock: Clock):
    watcher = FileWatcher(scene_file, clock=clock)
    os.utime(scene_file, ns=(10**18, 10**18))
    clock.tick()
    assert not watcher.changed()


def test_same_size_same_mtime_different_content_is_a_change(scene_file: Path, clock: Clock):
    """A coarse-mtime filesystem can give two edits the same stat; the hash still differs."""
    watcher = FileWatcher(scene_file, clock=clock)
    st = scene_file.stat()
    text = scene_file.read_text()
    scene_file.write_text(text.replace("radius: 10", "radius: 11"))
    os.utime(scene_file, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert scene_file.stat().st_size == st.st_size
    clock.tick()
    assert watcher.changed()


def test_vanishing_and_coming_back_are_changes(scene_file: Path, clock: Clock):
    watcher = FileWatcher(scene_file, clock=clock)
    text = scene_file.read_text()
    scene_file.unlink()
    clock.tick()
    assert watcher.changed()
    clock.tick()
    assert not watcher.changed()
    scene_file.write_text(text)
    clock.tick()
    assert watcher.changed()


def reloader(path: Path, clock: Clock, overrides: tuple[str, ...] = ()) -> SceneReloader:
    scene = load_scene(path, overrides)
    return SceneReloader(path, scene, overrides, watcher=FileWatcher(path, clock=clock))


def test_a_good_edit_reloads(scene_file: Path, clock: Clock):
    r = reloader(scene_file, clock)
    assert r.poll() is None
    scene_file.write_text(scene_file.read_text().replace("color: [1, 1, 0]", "color: [1, 0, 0]"))
    clock.tick()
    result = r.poll()
    assert isinstance(result, Reloaded)
    assert result.scene.lights[1].diffuse == (1, 0, 0)
    assert r.scene is result.scene and r.problems == ()


def test_a_bad_edit_keeps_the_last_good_scene_and_says_where(scene_file: Path, clock: Clock):
    r = reloader(scene_file, clock)
    good = r.scene
    text = scene_file.read_text()
    broken = text.replace("    color: [1, 1, 0]", "    colr: [1, 1, 0]")
    scene_file.write_text(broken)
    clock.tick()
    result = r.poll()
    assert isinstance(result, Failed)
    assert r.scene is good
    (problem,) = result.problems
    line = broken.splitlines().index("    colr: [1, 1, 0]") + 1
    assert (problem.file, problem.line, problem.column) == (str(scene_file), line, 5)
    assert str(result).startswith(f"{scene_file}:{line}:5: lights[1].colr: unknown key")
    assert r.problems == result.problems

    scene_file.write_text("lights: [\n")  # not YAML at all
    clock.tick()
    result = r.poll()
    assert isinstance(result, Failed) and result.problems[0].line is not None
    assert r.scene is good

    scene_file.write_text(text)
    clock.tick()
    assert isinstance(r.poll(), Reloaded)
    assert r.problems == ()


def test_a_missing_file_is_a_problem_not_a_crash(scene_file: Path, clock: Clock):
    r = reloader(scene_file, clock)
    scene_file.unlink()
    clock.tick()
    result = r.poll()
    assert isinstance(result, Failed) and "no such file" in str(result)


def test_overrides_apply_to_every_reload(scene_file: Path, clock: Clock):
    r = reloader(scene_file, clock, ("window.size=[400,400]",))
    scene_file.write_text(scene_file.read_text() + "\n")
    clock.tick()
    result = r.poll()
    assert isinstance(result, Reloaded) and result.scene.window.size == (400, 400)


def test_reject_goes_back_to_the_scene_before(scene_file: Path, clock: Clock):
    r = reloader(scene_file, clock)
    good = r.scene
    scene_file.write_text(scene_file.read_text() + "\n")
    clock.tick()
    assert isinstance(r.poll(), Reloaded)
    failed = r.reject("ShaderError: the driver said no")
    assert r.scene is good
    assert "ShaderError" in str(failed) and r.problems == failed.problems


def test_a_loader_bug_is_reported_not_raised(scene_file: Path, clock: Clock):
    good = load_scene(scene_file)

    def broken_loader(path: Path, overrides: object) -> None:
        raise ValueError("unexpected")

    r = SceneReloader(
        scene_file, good, watcher=FileWatcher(scene_file, clock=clock), loader=broken_loader
    )
    scene_file.write_text(scene_file.read_text() + "\n")
    clock.tick()
    result = r.poll()
    assert isinstance(result, Failed) and "ValueError: unexpected" in str(result)
    assert r.scene is good


def test_an_edit_saved_while_the_window_opens_is_reloaded(scene_file: Path, clock: Clock):
    # `eggscene run` makes the watcher before loading; the window and its reloader come
    # later, so an edit in between must still count as a change of what was loaded.
    watcher = FileWatcher(scene_file, clock=clock)
    scene = load_scene(scene_file)
    scene_file.write_text(scene_file.read_text().replace("color: [1, 1, 0]", "color: [1, 0, 0]"))
    reloader = SceneReloader(scene_file, scene, watcher=watcher)
    clock.tick()
    event = reloader.poll()
    assert isinstance(event, Reloaded)
    assert event.scene.lights[1].diffuse == (1, 0, 0)


def test_a_changed_mesh_file_reloads_the_scene(tmp_path: Path, clock: Clock):
    pytest.importorskip("trimesh", reason="shape: mesh reads files through trimesh")
    tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    (tmp_path / "m.obj").write_text(tri)
    path = tmp_path / "mesh.yaml"
    path.write_text("lights: []\nobjects:\n  - {name: m, shape: mesh, file: m.obj}\n")
    reloader = SceneReloader(path, load_scene(path), watcher=FileWatcher(path, clock=clock))
    first = reloader.scene.objects[0].shape
    clock.tick()
    assert reloader.poll() is None
    (tmp_path / "m.obj").write_text(tri.replace("v 0 1 0", "v 0 2.5 0"))  # the scene file unchanged
    clock.tick()
    outcome = reloader.poll()
    assert isinstance(outcome, Reloaded)
    assert outcome.scene.objects[0].shape.digest != first.digest
    clock.tick()
    assert reloader.poll() is None


COSTLY = """\
objects:
  - shape: parametric
    x: "(3 + cos(2*pi*v)) * cos(2*pi*u)"
    y: "sin(2*pi*v)"
    z: "(3 + cos(2*pi*v)) * sin(2*pi*u)"
    resolution: 1024
lights: []
"""


def test_a_costly_surface_is_built_in_the_thread_while_poll_returns_at_once(tmp_path: Path):
    """The mesh is built by another thread than the poll's, and polls keep returning None
    while it builds: counted, not timed (a poll took well under 50 ms)."""
    from eggscene.app.reload import build_meshes

    builders: list[threading.Thread] = []
    building = threading.Event()

    def prepare(scene):  # noqa: ANN001, ANN202 - build_meshes's
        builders.append(threading.current_thread())
        building.set()
        try:
            return build_meshes(scene)
        finally:
            building.clear()

    path = tmp_path / "s.yaml"
    path.write_text(COSTLY.replace("1024", "4"))
    r = SceneReloader(path, load_scene(path), watcher=FileWatcher(path, interval=0.02),
                      background=True, prepare=prepare)  # fmt: skip
    try:
        assert r.poll() is None
        path.write_text(COSTLY)  # about a second of building (1M vertices)
        during, result = 0, None
        deadline = time.monotonic() + 60  # a guard against a hang only
        while result is None and time.monotonic() < deadline:
            result = r.poll()
            during += result is None and building.is_set()
            time.sleep(0.01)
        assert isinstance(result, Reloaded)
        (shape,) = result.scene.shapes()
        assert result.meshes[shape].vertex_count == 1024 * 1024  # welded on u and v
        assert len(builders) == 1 and builders[0] is not threading.current_thread(), builders
        assert during >= 2, f"poll() waited for the mesh: {during} polls returned during it"
    finally:
        r.close()


def test_a_mesh_that_cannot_be_built_in_the_thread_is_the_files_problem(tmp_path: Path):
    path = tmp_path / "s.yaml"
    path.write_text(COSTLY.replace("1024", "4"))
    scene = load_scene(path)

    def refuse(_: object) -> dict:
        raise ValueError("no area")

    r = SceneReloader(path, scene, watcher=FileWatcher(path, interval=0.0), prepare=refuse)
    path.write_text(COSTLY.replace("1024", "5"))
    result = r.poll()
    assert isinstance(result, Failed) and "cannot build its meshes" in str(result)
    assert r.scene is scene


def test_a_changed_lighting_function_reloads_the_scene(tmp_path: Path, clock: Clock):
    term = "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V) { return %s; }\n"
    (tmp_path / "mine.glsl").write_text(term % "m.kd")
    path = tmp_path / "f.yaml"
    path.write_text("lighting: {function: mine.glsl}\nlights: [{name: a}]\n"
                    "objects: [{name: egg, shape: egg}]\n")
    reloader = SceneReloader(path, load_scene(path), watcher=FileWatcher(path, clock=clock))
    clock.tick()
    assert reloader.poll() is None
    (tmp_path / "mine.glsl").write_text(term % "m.ka")  # the scene file unchanged
    clock.tick()
    outcome = reloader.poll()
    assert isinstance(outcome, Reloaded)
    assert "m.ka" in outcome.scene.lighting.function_source
