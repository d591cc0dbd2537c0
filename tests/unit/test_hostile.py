"""Issue 16: hostile input and faults, one test (or a few) per class of failure found."""

from __future__ import annotations

import difflib
import math
import os
import subprocess
import sys
import threading
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
from counted_work import lines_run

from eggscene.app.reload import FileWatcher, SceneReloader
from eggscene.commands import common
from eggscene.config.loader import load_scene, load_scene_text
from eggscene.config.readers import SUGGESTION_BUDGET
from eggscene.errors import SceneError
from eggscene.geometry import transform
from tools.bench.loading import near_miss_text, objects_text

ROOT = Path(__file__).resolve().parents[2]
GOOD = (ROOT / "scenes" / "two_lights.yaml").read_text()
LIT = "lights: [{position: [0, 0, 10]}]\n"


def problems(text: str, overrides: list[str] | tuple = ()) -> tuple:
    with pytest.raises(SceneError) as caught:
        load_scene_text(text, name="s.yaml", overrides=list(overrides))
    return caught.value.problems


# 1. --set paths and values -------------------------------------------------------------


@pytest.mark.parametrize(
    "override",
    ["lights.²=1", "lights.[٣]=1", "lights." + "9" * 5000 + "=1", "lights[" + "9" * 5000 + "]=1",
     "lights.0.color=" + "[" * 5000, "lights.0.color=" + "{a: " * 3000, "title=a\n---\nb",
     "lights.0.color=" + "[" * 150 + "]" * 150],
)  # fmt: skip
def test_every_set_problem_is_a_located_message(override: str):
    found = problems(GOOD, [override])
    assert len(found) == 1 and found[0].file == "--set #1"


# 2. an empty document stays empty --------------------------------------------------------


@pytest.mark.parametrize("text", ["", "# a comment\n", "---\n", "--- # c\n...\n", "\n\n"])
def test_an_empty_file_stays_empty_whatever_is_set(text: str):
    found = problems(text, ["objects=[{shape: egg}]", "lights=[{position: [0, 0, 5]}]"])
    assert [p.message for p in found] == ["file is empty"]


# 3, 4. bounded reads of regular files only -------------------------------------------------


def test_the_watcher_reads_no_more_than_the_loader(tmp_path: Path):
    huge = tmp_path / "huge.yaml"
    huge.write_text(GOOD)
    tracemalloc.start()
    try:
        watcher = FileWatcher(huge, interval=0)
        with huge.open("r+b") as f:
            f.truncate(300_000_000)  # sparse
        assert watcher.changed()
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 10_000_000


@pytest.mark.parametrize("kind", ["fifo", "zero", "directory"])
def test_only_regular_files_are_read_and_refused_before_a_byte_is_read(
    tmp_path: Path, kind: str, monkeypatch: pytest.MonkeyPatch
):
    """Opened without blocking and refused on its fstat: not one os.read (a FIFO's would wait
    for a writer, /dev/zero's would go on to the size limit)."""
    path = tmp_path / "scene.yaml"
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "zero":
        path.symlink_to("/dev/zero")
    else:
        path.mkdir()
    reads = []
    read = os.read

    def counting(fd: int, size: int) -> bytes:
        reads.append(size)
        return read(fd, size)

    monkeypatch.setattr(os, "read", counting)
    with pytest.raises(SceneError, match="not a scene file") as caught:
        load_scene(path)
    assert caught.value.problems[0].file == str(path)
    watcher = FileWatcher(tmp_path / "other.yaml", interval=0)
    (tmp_path / "other.yaml").symlink_to(path)
    assert watcher.changed()  # seen as a change (the loader then says what it is)
    monkeypatch.undo()
    assert reads == []


def test_check_reads_standard_input_when_asked(tmp_path: Path):
    result = subprocess.run([sys.executable, "-m", "eggscene", "check", "-"], input=GOOD,
                            capture_output=True, text=True, cwd=ROOT, timeout=30)  # fmt: skip
    assert result.returncode == 0 and "<stdin>: ok" not in result.stderr, result.stderr


# 5. text that cannot be shown -------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new"),
    [("title: Egg lit by two coloured lights", 'title: "\\ud800"'),
     ("  - name: egg\n", '  - name: "a\\udc80"\n'),
     ("  white_shiny:", '  "\\udfff":')],
)  # fmt: skip
def test_a_lone_surrogate_is_a_located_error(old: str, new: str):
    found = problems(GOOD.replace(old, new))
    lines = GOOD.splitlines()
    assert found[0].line == next(i for i, x in enumerate(lines) if x.startswith(old.rstrip())) + 1
    assert "lone surrogate" in found[0].message


def test_a_file_name_that_is_not_utf8_is_printed(tmp_path: Path):
    name = os.fsencode(tmp_path) + b"/\xff\xfe.yaml"
    with open(name, "w") as f:
        f.write(GOOD)
    env = {**os.environ, "PYTHONIOENCODING": "utf-8:strict"}
    result = subprocess.run([sys.executable, "-m", "eggscene", "check", name],
                            capture_output=True, cwd=ROOT, env=env, timeout=30)  # fmt: skip
    assert result.returncode == 0 and b"Traceback" not in result.stderr, result.stderr
    assert b"\\xff\\xfe.yaml: ok" in result.stdout


# 6. near-linear checking, bounded output, reloading off the UI thread ----------------------


def test_numbering_unnamed_objects_costs_linear_work():
    """Automatic names were found by counting from 0 for every unnamed object (quadratic:
    minutes for 20,000 objects). The lines run for twice the objects must be about twice as
    many (quadratic numbering gives 2.7x at these sizes and tends to 4x); the time itself is
    tools.bench's (`--only loading`)."""
    small, large = (lines_run(lambda n=n: load_scene_text(objects_text(n))) for n in (600, 1200))
    assert 1.8 < large / small < 2.3, (small, large)
    scene = load_scene_text(objects_text(2000))
    assert len({o.name for o in scene.objects}) == 2000


def test_near_miss_names_are_compared_within_the_budget(monkeypatch: pytest.MonkeyPatch):
    """3,000 names that miss by a letter against 3,000 defined ones would be 9 million difflib
    comparisons (minutes): past SUGGESTION_BUDGET, hints stop suggesting. Counted where difflib
    takes each candidate (`SequenceMatcher.set_seq1`), and the report stays bounded."""
    compared = 0
    set_seq1 = difflib.SequenceMatcher.set_seq1

    def counting(self: difflib.SequenceMatcher, a: str) -> None:
        nonlocal compared
        compared += 1
        set_seq1(self, a)

    monkeypatch.setattr(difflib.SequenceMatcher, "set_seq1", counting)
    with pytest.raises(SceneError) as caught:
        load_scene_text(near_miss_text(3000))
    assert 0 < compared <= SUGGESTION_BUDGET <= 200_000  # a fraction of a second of difflib
    text = str(caught.value)
    assert "did you mean 'mat_00000'?" in text  # the first ones still get their hint
    assert len(text.splitlines()) == 51 and "and 2,950 more problems (3,000 in all)" in text
    assert len(text) < 20_000
    assert max(len(line) for line in text.splitlines()) < 400  # "defined: ..." is bounded


def test_reloading_does_not_block_the_caller(tmp_path: Path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    release, started = threading.Event(), threading.Event()
    loads: list[tuple[threading.Thread, bool]] = []  # (the loading thread, done)

    def slow(p: Path, overrides: list[str]):
        loads.append((threading.current_thread(), False))
        started.set()
        release.wait(10)  # a guard against a hang only: the test releases it
        loads[-1] = (loads[-1][0], True)
        return load_scene(p, overrides)

    reloader = SceneReloader(path, load_scene(path), watcher=FileWatcher(path, interval=0.01),
                             loader=slow, background=True)  # fmt: skip
    try:
        path.write_text(GOOD.replace("[0, 0, 1]", "[0, 1, 1]"))
        for _ in range(20):
            assert reloader.poll() is None  # the load waits; the poll does not
            time.sleep(0.01)
        assert started.wait(10)  # a guard against a hang only
        assert reloader.poll() is None  # and once more, with the load surely waiting
        # the polls came back while the load was still waiting, in a thread of its own
        assert [done for _, done in loads] == [False], loads
        assert loads[0][0] is not threading.current_thread()
        release.set()
        deadline = time.monotonic() + 10
        while (result := reloader.poll()) is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert result is not None and reloader.scene == load_scene(path)
    finally:
        release.set()
        reloader.close()


# 7. memory: a mesh budget, nothing kept per load ------------------------------------------


def test_a_scene_over_the_mesh_budget_is_refused_with_its_cost():
    eggs = "".join(f"  - {{shape: egg, resolution: {4 + 2 * i}}}\n" for i in range(1000))
    found = problems(LIT + "objects:\n" + eggs)
    assert len(found) == 1 and found[0].line is not None
    assert "vertices" in found[0].message and "MB" in found[0].message
    same = "".join("  - {shape: egg, resolution: 2048}\n" for _ in range(50))
    assert len(load_scene_text(LIT + "objects:\n" + same).objects) == 50  # one mesh


def test_loading_keeps_nothing():
    import gc

    for _ in range(20):
        load_scene_text(GOOD)
    tracemalloc.start()
    try:
        gc.collect()
        first = tracemalloc.take_snapshot()
        for _ in range(200):
            load_scene_text(GOOD)
        gc.collect()
        grown = sum(s.size_diff for s in tracemalloc.take_snapshot().compare_to(first, "filename"))
    finally:
        tracemalloc.stop()
    assert grown < 200_000  # 200 loads kept about 9 MB before


# 8. writing -------------------------------------------------------------------------------


def test_render_refuses_to_write_over_its_scene(tmp_path: Path):
    scene = tmp_path / "scene.png"
    scene.write_text(GOOD)
    (tmp_path / "link.png").symlink_to(scene)
    os.link(scene, tmp_path / "hard.png")
    for out in (scene, tmp_path / "link.png", tmp_path / "hard.png", tmp_path / ".." /
                tmp_path.name / "scene.png"):  # fmt: skip
        result = subprocess.run(
            [sys.executable, "-m", "eggscene", "render", str(scene), "-o", str(out)],
            capture_output=True, text=True, cwd=ROOT, timeout=60,
        )  # fmt: skip
        assert result.returncode == 2 and "is the scene file" in result.stderr
        assert scene.read_text() == GOOD


def test_a_failed_write_leaves_the_old_image(tmp_path: Path, monkeypatch):
    from PIL import Image

    old = tmp_path / "old.png"
    old.write_bytes(b"OLD")

    def full_disk(self, fp, *args, **kwargs):
        fp.write(b"\x89PNG partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Image.Image, "save", full_disk)
    assert common.save_image(np.zeros((4, 4, 3), np.uint8), str(old), "t") == 1
    assert old.read_bytes() == b"OLD" and sorted(os.listdir(tmp_path)) == ["old.png"]


# 9. a GL failure is one line ---------------------------------------------------------------


def test_pyglets_shader_exception_is_one_line(tmp_path: Path, monkeypatch, capsys):
    import types

    from eggscene.commands import render

    class ShaderException(BaseException):  # as pyglet's
        pass

    def failing(*args, **kwargs):
        raise ShaderException("Shader compilation failed:\n0:1(10): error: GLSL 3.30 unsupported")

    fake = types.ModuleType("eggscene.gl.headless")
    fake.HeadlessUnavailable, fake.render = RuntimeError, failing
    fake.TooManySamples = type("TooManySamples", (ValueError,), {})
    monkeypatch.setitem(sys.modules, "eggscene.gl.headless", fake)
    args = types.SimpleNamespace(scene=str(ROOT / "scenes" / "teapot.yaml"), overrides=[],
                                 output=str(tmp_path / "o.png"), size=None, time=0.0)  # fmt: skip
    assert render.run(args) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Shader compilation failed" in err


# 10. messages -------------------------------------------------------------------------------


def test_nesting_too_deep_is_located_and_a_big_file_is_no_alias_bomb():
    found = problems("a: " + "[" * 20_000)
    assert found[0].message.startswith("YAML nesting is too deep") and found[0].line == 1
    big = LIT + "objects:\n" + "".join("  - {shape: egg}\n" for _ in range(50_000))
    assert len(load_scene_text(big).objects) == 50_000


def test_cr_only_line_breaks_give_the_right_places():
    text = GOOD.replace("\n", "\r")
    bad = text.replace("fov_y: 70", "fov_y: \x01")
    line = GOOD.splitlines().index("  fov_y: 70") + 1
    assert problems(bad)[0].line == line


def test_a_negative_time_in_exponent_form_is_a_value():
    from eggscene.cli import build_parser
    from eggscene.commands import render

    parser, parsers = build_parser()
    render.add_arguments(parsers["render"])
    args = parser.parse_args(["render", "s.yaml", "-o", "o.png", "--time", "-1e308"])
    assert args.time == -1e308


# 11. extreme valid values -------------------------------------------------------------------


def test_extreme_values_are_drawn_right_or_refused_with_a_range():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        angle = transform.angle_at(math.radians(1e308), 1e308)
        assert 0 <= angle < math.tau
        assert transform.angle_at(2.0, 3.0) == 6.0
        p = transform.perspective(math.radians(1e-320), 1.0, 1.0, 100.0)
        assert np.all(np.isfinite(p)) and np.all(np.isfinite(p.astype(np.float32)))
        teapot = LIT + "objects: [{shape: teapot, %s}]\n"
        for value, key in (("scale: 1e-39", "scale"), ("scale: 1e300", "scale"),
                           ("size: 1e39", "size"), ("position: [1e308, 0, 0]", "position")):
            found = problems(teapot % value)
            assert found[0].path.startswith(f"objects[0].{key}")
            assert "1e+30" in str(found[0]) or "1e30" in str(found[0])
        spun = load_scene_text(LIT + "objects: [{shape: teapot, spin: {axis: [0, 1, 0], "
                               "speed: 1e308}}]\n").objects[0]  # fmt: skip
        assert np.all(np.isfinite(spun.local_matrix(1e308)))


# 12. live reload --------------------------------------------------------------------------


def test_a_same_size_rewrite_with_its_mtime_put_back_is_seen(tmp_path: Path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    old = os.stat(path)
    os.utime(path, ns=(old.st_atime_ns, old.st_mtime_ns - 10_000_000_000))  # not "racy"
    watcher = FileWatcher(path, interval=0)
    st = os.stat(path)
    path.write_text(GOOD.replace("[0, 0, 1]", "[0, 1, 1]"))
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert os.stat(path).st_size == st.st_size
    assert watcher.changed()
