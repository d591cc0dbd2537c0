"""eggscene export: world-space meshes with their normals, OBJ parsed back by a tiny parser."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from eggscene import geometry
from eggscene.cli import main
from eggscene.config.loader import load_scene

ROOT = Path(__file__).resolve().parents[2]
TORUS = str(ROOT / "scenes" / "torus.yaml")


def parse_obj(text: str) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """{object: (v (V, 3), vn (V, 3), faces (T, 3) 0-based into that object)}; every face
    index must be `a//a` (position and normal the same)."""
    objects: dict[str, list] = {}
    v, vn, current = [], [], None
    for line in text.splitlines():
        word, *rest = line.split()
        if word == "o":
            current = objects.setdefault(rest[0], [len(v), []])
        elif word == "v":
            v.append([float(x) for x in rest])
        elif word == "vn":
            vn.append([float(x) for x in rest])
        elif word == "f":
            pairs = [c.split("//") for c in rest]
            assert all(a == b for a, b in pairs) and len(pairs) == 3
            current[1].append([int(a) - 1 for a, _ in pairs])
    out = {}
    for name, (start, faces) in objects.items():
        f = np.array(faces) - start
        end = start + f.max() + 1
        out[name] = (np.array(v[start:end]), np.array(vn[start:end]), f)
    return out


def test_obj_round_trip_in_world_space(tmp_path):
    out = tmp_path / "t.obj"
    sets = ["--set", "objects[0].resolution=[16, 8]", "--set", "objects[0].position=[1, 2, 3]",
            "--set", "objects[0].scale=[2, 1, 0.5]"]  # fmt: skip
    assert main(["export", TORUS, "-o", str(out), *sets]) == 0
    ((name, (v, vn, f)),) = parse_obj(out.read_text()).items()
    scene = load_scene(TORUS, [s for s in sets if s != "--set"])
    (item,) = scene.draw_items()
    mesh = geometry.build(item.node.shape, np.float64)
    assert name == item.node.name and f.shape == mesh.triangles.shape
    m = item.model_matrix
    np.testing.assert_allclose(v, mesh.positions @ m[:3, :3].T + m[:3, 3], rtol=1e-8, atol=1e-8)
    # normals by the inverse transpose, unit, and on the winding's side (outward)
    expected = (np.linalg.inv(m[:3, :3]).T @ mesh.normals.T).T
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    np.testing.assert_allclose(vn, expected, atol=1e-8)
    a, b, c = (v[f[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    mean = vn[f[:, 0]] + vn[f[:, 1]] + vn[f[:, 2]]
    assert (np.sum(mean * face, axis=1) > 0).all()


def test_a_mirror_keeps_the_faces_outward(tmp_path):
    out = tmp_path / "m.obj"
    sets = ["--set", "objects[0].resolution=[16, 8]", "--set", "objects[0].scale=[-1, 1, 1]"]
    assert main(["export", TORUS, "-o", str(out), *sets]) == 0
    ((v, vn, f),) = parse_obj(out.read_text()).values()
    a, b, c = (v[f[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    assert (np.sum(face * (vn[f[:, 0]] + vn[f[:, 1]] + vn[f[:, 2]]), axis=1) > 0).all()


def test_object_filter_and_several_objects(tmp_path):
    out = tmp_path / "two.obj"
    path = str(ROOT / "scenes" / "egg_parametric.yaml")
    scene = load_scene(path)
    name = scene.draw_items()[0].node.name
    assert main(["export", path, "-o", str(out), "--object", name,
                 "--set", "objects[0].children[0].resolution=8"]) == 0  # fmt: skip
    assert list(parse_obj(out.read_text())) == [name]


def test_usage_errors_exit_2(tmp_path, capsys):
    assert main(["export", TORUS, "-o", str(tmp_path / "x.xyz")]) == 2
    assert ".obj, .ply, .stl, .glb" in capsys.readouterr().err
    assert main(["export", TORUS, "-o", str(tmp_path / "x.obj"), "--object", "nope"]) == 2
    err = capsys.readouterr().err
    assert "'nope'" in err and "the scene's are: torus" in err
    assert not (tmp_path / "x.obj").exists()


def test_binary_formats_without_trimesh_say_so(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "trimesh", None)  # `import trimesh` fails, as uninstalled
    assert main(["export", TORUS, "-o", str(tmp_path / "x.glb")]) == 2
    err = capsys.readouterr().err
    assert "trimesh" in err and ".obj" in err


@pytest.mark.parametrize("kind", ["ply", "stl", "glb"])
def test_binary_formats_through_trimesh(tmp_path, kind):
    trimesh = pytest.importorskip("trimesh")
    out = tmp_path / f"t.{kind}"
    assert main(["export", TORUS, "-o", str(out), "--set", "objects[0].resolution=[16, 8]"]) == 0
    loaded = trimesh.load(out, force="mesh")
    assert len(loaded.faces) == 2 * 16 * 8
    assert loaded.is_watertight or kind == "stl"


@pytest.mark.parametrize("kind", ["ply", "glb"])
def test_ply_and_glb_keep_the_drawn_normals(tmp_path, kind):
    """The torus's derived normals, not ones made up from the faces: PLY's nx ny nz (trimesh
    writes them only when asked) and glTF's NORMAL, as OBJ's vn."""
    trimesh = pytest.importorskip("trimesh")
    out = tmp_path / f"t.{kind}"
    assert main(["export", TORUS, "-o", str(out), "--set", "objects[0].resolution=[16, 8]"]) == 0
    if kind == "ply":
        header = out.read_bytes().split(b"end_header")[0].decode()
        assert all(f"property float {n}" in header for n in ("nx", "ny", "nz"))
    loaded = trimesh.load(out, process=False)
    if isinstance(loaded, trimesh.Scene):  # a .glb: one geometry per object
        (loaded,) = loaded.geometry.values()
    obj = tmp_path / "t.obj"
    assert main(["export", TORUS, "-o", str(obj), "--set", "objects[0].resolution=[16, 8]"]) == 0
    lines = obj.read_text().splitlines()
    drawn = np.array([[float(x) for x in line.split()[1:]] for line in lines
                      if line.startswith("vn ")])  # fmt: skip
    read = np.asarray(loaded.vertex_normals)
    # each normal read back is one of the drawn ones (to float32): the faces' own average
    # on this coarse torus is degrees away from the derived normals
    nearest = np.abs(read[:, None, :] - drawn[None, :, :]).max(axis=2).min(axis=1)
    assert len(read) == len(drawn) and nearest.max() < 1e-6
    faces = trimesh.Trimesh(loaded.vertices, loaded.faces, process=False).vertex_normals
    assert np.abs(faces - read).max() > 1e-2
