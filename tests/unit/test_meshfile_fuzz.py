"""Random mesh files (headers with random counts, bodies of random lines and bytes): the scene
loads, or fails with a clean SceneError, in bounded work (lines of eggscene and trimesh run,
and memory, counted: no time is asserted); a loaded mesh has finite vertices and valid
indices. Each test a few seconds (`max_examples` modest; no per-example `deadline`, a timing
assert by another name)."""

from __future__ import annotations

import contextlib

import numpy as np
from counted_work import lines_and_peak
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eggscene import SceneError, geometry
from eggscene.config.loader import load_scene

with contextlib.suppress(ImportError):  # imported before counting: the count is of reading
    import trimesh  # noqa: F401

FIXTURE = [HealthCheck.function_scoped_fixture]  # tmp_path is rewritten by each example
numbers = st.one_of(st.integers(-3, 10).map(str), st.floats(allow_nan=True).map(repr),
                    st.sampled_from(["1e39", "-0", "nan", "inf", "x"]))  # fmt: skip
obj_lines = st.one_of(
    st.tuples(st.just("v"), numbers, numbers, numbers).map(" ".join),
    st.lists(numbers, min_size=1, max_size=5).map(lambda xs: "f " + " ".join(xs)),
    st.text(max_size=20),
    st.binary(max_size=20).map(lambda b: b.decode("latin-1")),
)
counts = st.one_of(st.integers(0, 10), st.integers(0, 10**12))
ply_headers = st.tuples(st.sampled_from(["ascii", "binary_little_endian", "binary_big_endian"]),
                        counts, counts).map(lambda t: (
    f"ply\nformat {t[0]} 1.0\nelement vertex {t[1]}\nproperty float x\nproperty float y\n"
    f"property float z\nelement face {t[2]}\nproperty list uchar int vertex_indices\n"
    "end_header\n"))  # fmt: skip


def _load(tmp_path, name: str, data: bytes) -> None:
    (tmp_path / name).write_bytes(data)
    scene_file = tmp_path / "s.yaml"
    scene_file.write_text(f"lights: []\nobjects:\n  - shape: mesh\n    file: {name}\n")
    loaded = []

    def read() -> None:
        with contextlib.suppress(SceneError):
            loaded.append(load_scene(scene_file))

    lines, peak = lines_and_peak(read, ("eggscene", "trimesh"), memory=True)
    # 900 examples measured at most 2,284 lines and 1.2 MB (the reader's 1 MB buffer): a
    # declared count of 10**12 read or allocated before it is refused would be far more
    assert lines < 20_000 and peak < 5_000_000, (lines, peak)
    if not loaded:
        return
    scene = loaded[0]
    mesh = geometry.build(scene.objects[0].shape)
    assert np.isfinite(mesh.positions).all()
    assert mesh.triangles.max() < len(mesh.positions)


@settings(max_examples=80, deadline=None, suppress_health_check=FIXTURE)
@given(st.lists(obj_lines, max_size=12))
def test_random_obj_files_load_or_fail_cleanly(tmp_path, lines):
    _load(tmp_path, "m.obj", "\n".join(lines).encode("utf-8", "surrogateescape"))


@settings(max_examples=60, deadline=None, suppress_health_check=FIXTURE)
@given(ply_headers, st.binary(max_size=200))
def test_random_ply_headers_and_bodies_load_or_fail_cleanly(tmp_path, header, body):
    _load(tmp_path, "m.ply", header.encode() + body)


@settings(max_examples=40, deadline=None, suppress_health_check=FIXTURE)
@given(st.binary(min_size=0, max_size=300), st.integers(0, 10**9))
def test_random_stl_files_load_or_fail_cleanly(tmp_path, body, count):
    _load(tmp_path, "m.stl", bytes(80) + count.to_bytes(4, "little") + body)
