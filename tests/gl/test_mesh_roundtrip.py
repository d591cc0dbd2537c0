"""The round trip of issue 13: scenes/torus.yaml's parametric torus exported with
`eggscene export` to OBJ and loaded back as `shape: mesh` (normals from the file) draws what
the original draws, within 1 level at every interior pixel."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.cli import main
from eggscene.config.loader import load_scene
from eggscene.gl import headless

pytest.importorskip("trimesh", reason="shape: mesh reads files through trimesh (the mesh extra)")

ROOT = Path(__file__).resolve().parents[2]
TORUS = ROOT / "scenes" / "torus.yaml"
SIZE = (200, 200)


def interior(mask: np.ndarray, steps: int = 2) -> np.ndarray:
    """`mask` less `steps` pixels at its edges (4-neighbours): silhouettes rasterise a
    little differently for two meshes of the same positions, interiors do not."""
    inside = mask.copy()
    for _ in range(steps):
        shrunk = inside.copy()
        shrunk[1:] &= inside[:-1]
        shrunk[:-1] &= inside[1:]
        shrunk[:, 1:] &= inside[:, :-1]
        shrunk[:, :-1] &= inside[:, 1:]
        shrunk[[0, -1]] = False
        shrunk[:, [0, -1]] = False
        inside = shrunk
    return inside


def test_an_exported_torus_loaded_back_as_a_mesh_draws_the_same(gl_context, tmp_path):
    assert main(["export", str(TORUS), "-o", str(tmp_path / "torus.obj")]) == 0
    text = TORUS.read_text()
    start = text.index("    shape: parametric")
    end = text.index("    material:")
    (tmp_path / "torus_mesh.yaml").write_text(
        text[:start] + "    shape: mesh\n    file: torus.obj\n" + text[end:])
    original = load_scene(TORUS)
    loaded = load_scene(tmp_path / "torus_mesh.yaml")
    shape = loaded.objects[0].shape
    assert shape.kind == "mesh" and shape.normals == "file"
    a = headless.render(original, size=SIZE).astype(np.int16)
    b = headless.render(loaded, size=SIZE).astype(np.int16)
    drawn = (a.sum(axis=2) > 0) & (b.sum(axis=2) > 0)
    inside = interior(drawn)
    assert inside.mean() > 0.1, "the torus covers the picture's middle"
    difference = np.abs(a - b).max(axis=2)[inside]
    print(f"round trip: max {difference.max()} mean {difference.mean():.4f} levels over "
          f"{inside.sum()} interior pixels")
    assert difference.max() <= 1, f"{(difference > 1).sum()} interior pixels off by > 1"
    silhouette = (a.sum(axis=2) > 0) != (b.sum(axis=2) > 0)
    assert silhouette.sum() <= 0.01 * drawn.sum(), "the same outline"
