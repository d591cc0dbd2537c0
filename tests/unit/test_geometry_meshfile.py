"""`shape: mesh`: files written here by hand, read at load, normals of each mode, fit, errors
located at the `file` value, and the shape's key (resolved path and content hash)."""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

from eggscene import geometry
from eggscene.config.loader import load_scene
from eggscene.errors import SceneError
from eggscene.geometry import meshfile
from eggscene.scene.shapes import mesh as mesh_shape

pytest.importorskip("trimesh", reason="shape: mesh reads files through trimesh (the mesh extra)")

# The unit cube [0, 1]^3, quads counter-clockwise seen from outside.
CUBE = """\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""

# A regular tetrahedron centred on the origin, outward.
TETRA_V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
TETRA_F = [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)]


def tetra_ply(normals: bool) -> str:
    props = "property float nx\nproperty float ny\nproperty float nz\n" if normals else ""
    head = (f"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            f"property float z\n{props}element face 4\nproperty list uchar int vertex_indices\n"
            "end_header\n")
    rows = [" ".join(f"{x:g}" for x in (*v, *((0, 0, 2) if normals else ()))) for v in TETRA_V]
    return head + "\n".join(rows) + "\n" + "\n".join(f"3 {a} {b} {c}" for a, b, c in TETRA_F) + "\n"


def tetra_stl() -> str:
    out = ["solid t"]
    for f in TETRA_F:
        out += ["facet normal 0 0 0", "outer loop"]
        out += [f"vertex {' '.join(f'{x:g}' for x in TETRA_V[i])}" for i in f]
        out += ["endloop", "endfacet"]
    return "\n".join(out + ["endsolid t", ""])


def scene(tmp_path, file: str, extra: str = "") -> str:
    path = tmp_path / "scene.yaml"
    path.write_text(f"lights: []\nobjects:\n  - name: m\n    shape: mesh\n    file: {file}\n"
                    + "".join(f"    {line}\n" for line in extra.splitlines()))
    return str(path)


def load_mesh(tmp_path, name: str, text: str, extra: str = ""):
    (tmp_path / name).write_text(text)
    s = load_scene(scene(tmp_path, name, extra)).objects[0].shape
    return s, geometry.build(s, np.float64)


def problems(path: str) -> list:
    with pytest.raises(SceneError) as caught:
        load_scene(path)
    return list(caught.value.problems)


# ---------------------------------------------------------------------------- normals


def test_cube_angle_weighted_normals_are_the_diagonals_whatever_the_split(tmp_path):
    s, m = load_mesh(tmp_path, "cube.obj", CUBE)
    assert s.normals == "file" and m.vertex_count == 8 == s.vertices  # no vn: angle_weighted
    expected = (m.positions - 0.5) / np.linalg.norm(m.positions - 0.5, axis=1, keepdims=True)
    np.testing.assert_allclose(m.normals, expected, atol=1e-12)
    assert m.closed and m.positions.dtype == np.float64
    assert geometry.build(s).positions.dtype == np.float32  # as the other shapes


def test_cube_area_weighted_depends_on_the_split(tmp_path):
    _, m = load_mesh(tmp_path, "cube.obj", CUBE, "normals: area_weighted")
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1)
    outward = np.einsum("ij,ij->i", m.normals, m.positions - 0.5)
    assert (outward > 0).all()
    assert not np.allclose(np.abs(m.normals), 1 / np.sqrt(3))  # two triangles on some faces


def test_tetrahedron_both_weightings_point_from_the_centre(tmp_path):
    expected = TETRA_V / np.sqrt(3)
    for mode in ("angle_weighted", "area_weighted"):
        _, m = load_mesh(tmp_path, "t.ply", tetra_ply(False), f"normals: {mode}")
        order = [int(np.argmin(np.linalg.norm(TETRA_V - p, axis=1))) for p in m.positions]
        np.testing.assert_allclose(m.normals, expected[order], atol=1e-7)
        assert m.closed


def test_faceted_unwelds_each_triangle_with_its_face_normal(tmp_path):
    _, m = load_mesh(tmp_path, "cube.obj", CUBE, "normals: faceted")
    assert m.vertex_count == 36 and m.triangle_count == 12
    np.testing.assert_allclose(m.normals[m.triangles[:, 0]], m.face_normals(), atol=1e-12)
    assert sorted(map(tuple, np.unique(np.abs(m.normals), axis=0))) == [
        (0, 0, 1), (0, 1, 0), (1, 0, 0)]


def test_file_normals_are_used_normalised(tmp_path):
    s, m = load_mesh(tmp_path, "t.ply", tetra_ply(True))
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1.0], (4, 1)))  # (0, 0, 2) in file
    _, computed = load_mesh(tmp_path, "t.ply", tetra_ply(True), "normals: angle_weighted")
    assert not np.allclose(computed.normals, [0, 0, 1])


def test_obj_vn_round_trips_and_stl_has_none(tmp_path):
    obj = CUBE.split("f ")[0] + "vn 0 0 -3\n" + "".join(
        f"f {' '.join(f'{i}//1' for i in line.split()[1:])}\n"
        for line in CUBE.splitlines() if line.startswith("f "))
    _, m = load_mesh(tmp_path, "vn.obj", obj)
    np.testing.assert_allclose(m.normals, np.tile([0, 0, -1.0], (len(m.normals), 1)))
    (tmp_path / "t.stl").write_text(tetra_stl())
    path = scene(tmp_path, "t.stl", "normals: file")
    loaded = load_scene(path)
    (warning,) = [w for w in loaded.warnings if "vertex normals" in w.message]
    assert (warning.line, warning.path) == (6, "objects[0].normals")
    m = geometry.build(loaded.objects[0].shape, np.float64)
    assert m.vertex_count == 4 and m.closed  # STL's corners welded


def test_open_or_inside_out_meshes_are_not_closed(tmp_path):
    _, m = load_mesh(tmp_path, "open.obj", CUBE.rsplit("f ", 1)[0])
    assert not m.closed
    flipped = "".join(
        "f " + " ".join(reversed(line.split()[1:])) + "\n" if line.startswith("f ") else line + "\n"
        for line in CUBE.splitlines())
    _, m = load_mesh(tmp_path, "inside_out.obj", flipped)
    assert not m.closed


def test_fit_scales_about_the_bounding_box_centre(tmp_path):
    s, m = load_mesh(tmp_path, "cube.obj", CUBE, "fit: 2")
    assert s.fit == 2.0
    centre = (m.positions.min(axis=0) + m.positions.max(axis=0)) / 2
    np.testing.assert_allclose(centre, 0.5)
    np.testing.assert_allclose(np.linalg.norm(m.positions - centre, axis=1).max(), 2)


def test_a_gltf_scene_is_one_mesh_by_its_transforms(tmp_path):
    import trimesh

    box = trimesh.creation.box((1, 1, 1))
    sc = trimesh.Scene()
    sc.add_geometry(box, transform=trimesh.transformations.translation_matrix((5, 0, 0)))
    sc.add_geometry(box, transform=trimesh.transformations.translation_matrix((-5, 0, 0)))
    (tmp_path / "two.glb").write_bytes(sc.export(file_type="glb"))
    s = load_scene(scene(tmp_path, "two.glb", "normals: faceted")).objects[0].shape
    m = geometry.build(s, np.float64)
    assert m.triangle_count == 24
    np.testing.assert_allclose(sorted(set(np.round(m.positions[:, 0], 6))), [-5.5, -4.5, 4.5, 5.5])


# ----------------------------------------------------------------------------- errors


def test_a_missing_file_is_located_at_its_value(tmp_path):
    (p,) = problems(scene(tmp_path, "nothere.obj"))
    assert (p.line, p.column, p.path, p.message) == (5, 11, "objects[0].file", "no such file")
    assert "relative to the scene file" in p.hint


def test_non_regular_over_limit_corrupt_and_unknown_files(tmp_path, monkeypatch):
    (tmp_path / "dir.obj").mkdir()
    assert "is a directory, not a mesh file" in problems(scene(tmp_path, "dir.obj"))[0].message
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.obj")
        assert "FIFO" in problems(scene(tmp_path, "fifo.obj"))[0].message  # and never blocks
    (tmp_path / "big.obj").write_text(CUBE)
    monkeypatch.setattr(mesh_shape, "MESH_FILE_BYTES", 100)
    assert "over the 100-byte limit" in problems(scene(tmp_path, "big.obj"))[0].message
    monkeypatch.undo()
    (tmp_path / "words.obj").write_text("not an obj at all\n")
    (p,) = problems(scene(tmp_path, "words.obj"))
    assert p.message == "the file has no triangles" and (p.line, p.column) == (5, 11)
    (tmp_path / "junk.obj").write_bytes(b"\x00\xff\xfe" * 100)
    # bytes that are not text are read as text with replacements: no faces in them
    assert problems(scene(tmp_path, "junk.obj"))[0].message == "the file has no triangles"
    (tmp_path / "junk.glb").write_bytes(b"glTF\x02\x00\x00\x00garbage")
    assert "trimesh cannot read it as .glb" in problems(scene(tmp_path, "junk.glb"))[0].message
    (tmp_path / "m.xyz").write_text(CUBE)
    assert problems(scene(tmp_path, "m.xyz"))[0].message == "unknown mesh format .xyz"


def test_without_trimesh_the_message_says_how_to_install_it(tmp_path, monkeypatch):
    (tmp_path / "cube.obj").write_text(CUBE)
    monkeypatch.setitem(sys.modules, "trimesh", None)  # import trimesh: ImportError
    (p,) = problems(scene(tmp_path, "cube.obj"))
    assert "needs trimesh" in p.message and "pip install 'eggscene[mesh]'" in p.hint
    assert (p.line, p.column) == (5, 11)


def test_a_mesh_counts_against_the_scene_budget(tmp_path, monkeypatch):
    from eggscene.config import walker

    class Small(walker.MeshBudget):
        def __init__(self) -> None:
            super().__init__(limit=30)

    monkeypatch.setattr(walker, "MeshBudget", Small)
    (tmp_path / "cube.obj").write_text(CUBE)
    load_scene(scene(tmp_path, "cube.obj"))  # 8 vertices
    assert "over the budget of 30" in problems(scene(tmp_path, "cube.obj",
                                                     "normals: faceted"))[0].message


# -------------------------------------------------------------------------------- key


def test_the_key_is_the_resolved_path_and_the_content(tmp_path, monkeypatch):
    (tmp_path / "cube.obj").write_text(CUBE)
    path = scene(tmp_path, "cube.obj")
    monkeypatch.chdir("/")  # relative to the scene file, not the working directory
    a, b = (load_scene(path).objects[0].shape for _ in range(2))
    assert a == b and hash(a) == hash(b) and a.file == str(tmp_path.resolve() / "cube.obj")
    (tmp_path / "cube.obj").write_text(CUBE.replace("v 1 1 1", "v 1 1 2"))
    c = load_scene(path).objects[0].shape
    assert c != a and c.digest != a.digest and c.file == a.file
    m = geometry.build(c, np.float64)
    assert m.positions[:, 2].max() == 2
    meshfile._BUILT.clear()  # not cached: read again, and a changed file is refused
    (tmp_path / "cube.obj").write_text(CUBE)
    with pytest.raises(meshfile.MeshFileError, match="changed since the scene was loaded"):
        geometry.build(c)
    assert geometry.build(a).vertex_count == 8


def test_a_latin1_comment_in_an_obj_is_read(tmp_path):
    (tmp_path / "cube.obj").write_bytes("# caf\xe9 cr\xe9\xe9\n".encode("latin-1")
                                         + CUBE.encode())  # fmt: skip
    loaded = load_scene(scene(tmp_path, "cube.obj"))
    assert loaded.objects[0].shape.vertices > 0


def test_an_obj_index_0_is_refused_at_its_line(tmp_path):
    (tmp_path / "zero.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 0 1 2\n")
    (p,) = problems(scene(tmp_path, "zero.obj"))
    assert p.message == "line 5: a face index is 0" and "count from 1" in p.hint
    (tmp_path / "ten.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/10 2/10 3/10\n")
    load_scene(scene(tmp_path, "ten.obj"))  # 10 is not 0


def test_the_format_is_the_name_the_scene_uses_not_a_link_targets(tmp_path):
    (tmp_path / "data").write_text(CUBE)  # no extension
    (tmp_path / "cube.obj").symlink_to(tmp_path / "data")
    scene_ = load_scene(scene(tmp_path, "cube.obj"))
    assert geometry.build(scene_.objects[0].shape).triangle_count == 12


def _binary_ply(vertices: int, faces: int, body: bytes) -> bytes:
    return (f"ply\nformat binary_little_endian 1.0\nelement vertex {vertices}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
            ).encode() + body  # fmt: skip


def test_declared_counts_are_bounded_before_trimesh_parses(tmp_path, monkeypatch):
    from eggscene.geometry import meshfile

    n = meshfile.MAX_TRIANGLES + 1
    (tmp_path / "big.ply").write_bytes(_binary_ply(3, n, bytes(13 * n + 36)))
    (tmp_path / "lies.ply").write_bytes(_binary_ply(3, 1000, bytes(100)))

    def no_trimesh(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        raise AssertionError("trimesh was called")

    import trimesh

    monkeypatch.setattr(trimesh, "load", no_trimesh)
    (big,) = problems(scene(tmp_path, "big.ply"))
    assert f"{n:,} faces, over the limit" in big.message
    (lies,) = problems(scene(tmp_path, "lies.ply"))
    assert "more than its" in lies.message
