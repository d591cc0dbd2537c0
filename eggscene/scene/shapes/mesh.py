"""`shape: mesh`: a triangle mesh from a file (`eggscene.geometry.meshfile`, through trimesh)."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

from eggscene.files import Unreadable, read_regular
from eggscene.options import MESH_FORMATS, MESH_NORMALS
from eggscene.scene.fields import Checks, Choice, Field, Number, Table, Text
from eggscene.scene.shape import EXTENT_LIMIT, Shape

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh

# A mesh file's limit: 64 MB is an OBJ of about a million vertices; the mesh built from it
# also counts against the scene's budget of vertices (eggscene.config.budget, 5 million).
MESH_FILE_BYTES = 64_000_000


@dataclass(frozen=True)
class MeshFile(Shape):
    """The mesh in `file` (resolved, absolute), the SHA-256 `digest` of its content (a
    changed file is a new digest, so a new shape), `normals` as `MESH_NORMALS`, `fit` radius
    (None: as in the file) and the `vertices` its mesh has, counted when it was loaded."""

    kind: ClassVar[str] = "mesh"
    file: str = ""
    normals: str = "file"
    fit: float | None = None
    digest: str = ""
    vertices: int = 0

    def vertex_count(self) -> int:
        return self.vertices

    def files(self) -> tuple[str, ...]:
        return (self.file,) if self.file else ()

    def build(self, dtype: type) -> Mesh:
        from eggscene.geometry import meshfile

        return meshfile.mesh(self, MESH_FILE_BYTES, dtype=dtype)


def _check_mesh(c: Checks) -> None:
    """Read the file now (bounded, a regular file only), so that `check` reports a missing,
    unreadable or corrupt mesh at its `file`: the key becomes its resolved path and content
    hash, and the mesh is built and counted (numpy and trimesh are imported only here)."""
    written = c.values.get("file")
    if not written:
        return  # reported already
    # absolute, but not resolved: the format is the name the scene uses, not a link target's
    path = Path(os.path.abspath(c.directory / written))
    c.values["file"] = str(path)
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in MESH_FORMATS:
        c.error("file", f"unknown mesh format {'.' + suffix if suffix else '(no extension)'}",
                "the file name ends in " + ", ".join(f".{f}" for f in MESH_FORMATS))
        return
    try:
        raw = read_regular(path, MESH_FILE_BYTES, "mesh",
                           "decimate it (e.g. Blender's Decimate modifier) or export .glb")
    except Unreadable as error:
        hint = error.hint or "the path is relative to the scene file's folder"
        c.error("file", error.message, hint)
        return
    from eggscene.geometry.meshfile import MeshFileError, digest, load  # numpy, trimesh

    try:
        mesh, file_normals = load(path, raw, c.values["normals"], c.values.get("fit"))
    except MeshFileError as error:
        c.error("file", error.message, error.hint)
        return
    c.values["digest"], c.values["vertices"] = digest(raw), mesh.vertex_count
    if c.given("normals") and c.values["normals"] == "file" and not file_normals:
        c.warn("normals", "the file has no vertex normals; angle_weighted ones are drawn",
               "write normals: angle_weighted, area_weighted or faceted")


MESH = Table(
    MeshFile.kind,
    MeshFile,
    (
        Field("file", Text(), "the mesh file: " + ", ".join(f".{f}" for f in MESH_FORMATS)
              + ", relative to the scene file's folder; read when the scene loads (so "
              "`eggscene check` reports a missing or corrupt file), at most "
              f"{MESH_FILE_BYTES:,} bytes, its mesh within the scene's vertex budget; a "
              ".gltf's buffers must be embedded; needs trimesh (pip install "
              "'eggscene[mesh]')", required=True, example="bunny.obj"),
        Field("normals", Choice(MESH_NORMALS), "file: the file's vertex normals, normalised, "
              "where it has them (STL has none), else angle_weighted; angle_weighted: the "
              "faces' normals weighted by their angles at the vertex; area_weighted: by their "
              "areas; faceted: one normal per triangle. The computed ones weld vertices at "
              "equal positions first"),
        Field("fit", Number(low=0.0, high=EXTENT_LIMIT, low_open=True), "scale the mesh so "
              "that its farthest vertex is this far from the centre of its bounding box, "
              "which stays where it is (default: the file's size)", default=None,
              example=1.0),
    ),
    doc="A triangle mesh from a file, read through trimesh (the `mesh` extra). A file's scene "
    "(glTF nodes, OBJ objects) is one mesh, each part by its transform; nothing the file "
    "names (materials, external buffers) is opened. Back faces are culled only when trimesh "
    "finds the mesh watertight, consistently wound and facing out. Live reload watches the "
    "file too.",
    check=_check_mesh,
)
