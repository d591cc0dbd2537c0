"""Meshes from files (`shape: mesh`): OBJ, PLY, STL, glTF / GLB read through trimesh.

The file is read once at load (`eggscene.scene.shapes.mesh`'s check: bounded, regular files only,
hashed), parsed from those bytes with no resolver, so that nothing a file names (an OBJ's
`mtllib`, a glTF's external buffers) is ever opened, and the mesh is built then; the shape's
key is the resolved path and the content's SHA-256, and `mesh(shape)` takes the built mesh
from a small cache under that key (reading the file again only when it is not there).

A scene (glTF's nodes, an OBJ's objects) becomes one mesh: each geometry by its node's
transform, normals by the inverse transpose, winding reversed under a mirror.

Normals (`normals`):

- `file`: the file's vertex normals, normalised (a zero one stays zero: ambient light only);
  where the file has none (STL has face normals only), `angle_weighted`.
- `angle_weighted`: at each vertex the sum of its faces' unit normals, each weighted by the
  face's angle at that corner (independent of how the faces are split into triangles).
- `area_weighted`: the sum of its faces' normals weighted by their areas.
- `faceted`: one normal per triangle, the triangles unwelded.

The computed modes weld vertices at exactly equal positions first (a file's seams of normals
or texture coordinates split them), so that a smooth mesh is smooth across them.
"""

from __future__ import annotations

import hashlib
import io
import re
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import DTypeLike

from eggscene.errors import BuildError
from eggscene.files import Unreadable, read_regular
from eggscene.geometry.mesh import Mesh, with_normal_mode
from eggscene.options import MESH_FORMATS

if TYPE_CHECKING:
    from eggscene.scene.shapes.mesh import MeshFile

TRIMESH_HINT = "pip install 'eggscene[mesh]' (or: pip install trimesh)"


class MeshFileError(BuildError):
    """A mesh file that cannot be used: `message` and a `hint` (or None)."""


@dataclass(frozen=True, eq=False)
class Parsed:
    """A file's triangles as one mesh: positions (V, 3) float64 and triangles (T, 3) int64
    in the file's space, and its vertex normals (V, 3) float64, or None."""

    positions: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray | None


def digest(raw: bytes) -> str:
    """The content key of a mesh file: SHA-256, hex."""
    return hashlib.sha256(raw).hexdigest()


# The triangles a mesh file may declare: trimesh's parse and our weld and normals cost about
# 560 bytes and 20 us a triangle (measured: a binary PLY of 1 M faces, 644 MB peak and 23 s),
# so 1.5 M keeps one file under about 1 GB, checked from the header before trimesh starts.
MAX_TRIANGLES = 1_500_000
# The fewest bytes a vertex and a face take in each format (a binary PLY's three float32s
# and a list of three int32s with its count byte; an OBJ's "v 0 0 0" and "f 1 2 3" lines):
# a header that declares more than the file can hold is refused, not trusted.
_MIN_BYTES = {"ply_binary": (12, 13), "ply_ascii": (6, 8)}
# An OBJ face index of 0 (or -0): OBJ counts from 1, and trimesh would take it as the last.
_OBJ_ZERO_INDEX = re.compile(rb"(?m)^f(?=[ \t])[^\n]*?[ \t/]-?0+(?=[/ \t\r\n]|$)")


def declared(raw: bytes, suffix: str) -> tuple[int, int] | None:
    """(vertices, triangles) a file says it holds, from its header or by counting its lines,
    without parsing it; None when the format does not say (a glTF's buffers bound it)."""
    if suffix == "ply":
        end = raw.find(b"end_header")
        header = raw[: end if end >= 0 else 4096].decode("ascii", "replace")
        counts = dict(re.findall(r"(?m)^element[ \t]+(\w+)[ \t]+(\d+)", header))
        vertices, faces = int(counts.get("vertex", 0)), int(counts.get("face", 0))
        kind = "ply_ascii" if re.search(r"(?m)^format[ \t]+ascii", header) else "ply_binary"
        per_vertex, per_face = _MIN_BYTES[kind]
        if vertices * per_vertex + faces * per_face > len(raw):
            raise MeshFileError(f"the header declares {vertices:,} vertices and {faces:,} "
                                f"faces, more than its {len(raw):,} bytes can hold",
                                "is it a valid, complete file?")  # fmt: skip
        return vertices, faces
    if suffix == "obj":
        return (raw.count(b"\nv ") + raw.startswith(b"v "),
                raw.count(b"\nf ") + raw.startswith(b"f "))
    if suffix == "stl":
        if raw[:5].lower() == b"solid" and b"facet" in raw[:1024]:
            return 3 * raw.count(b"facet normal"), raw.count(b"facet normal")
        faces = int.from_bytes(raw[80:84], "little") if len(raw) >= 84 else 0
        if 84 + 50 * faces > len(raw):
            raise MeshFileError(f"the header declares {faces:,} triangles, more than its "
                                f"{len(raw):,} bytes can hold", "is it a complete .stl?")
        return 3 * faces, faces
    return None


def _check_declared(raw: bytes, suffix: str) -> bytes:
    """`raw` as trimesh should read it: refused when it declares more than MAX_TRIANGLES (or
    the vertex budget) or holds an OBJ index 0; an OBJ that is not UTF-8 (a Latin-1 comment)
    decoded with replacement, as trimesh would otherwise guess with an optional package."""
    counts = declared(raw, suffix)
    if counts is not None:
        vertices, triangles = counts
        if triangles > MAX_TRIANGLES or vertices > 3 * MAX_TRIANGLES:  # 3: a triangle soup's
            raise MeshFileError(f"it declares {vertices:,} vertices and {triangles:,} faces, "
                                f"over the limit of {MAX_TRIANGLES:,} triangles and "
                                f"{3 * MAX_TRIANGLES:,} vertices",
                                "decimate it (e.g. Blender's Decimate modifier)")  # fmt: skip
    if suffix == "obj":
        zero = _OBJ_ZERO_INDEX.search(raw)
        if zero is not None:
            line = raw.count(b"\n", 0, zero.start()) + 1
            raise MeshFileError(f"line {line}: a face index is 0", "OBJ indices count from 1")
        try:
            raw.decode("utf-8")
        except UnicodeDecodeError:
            raw = raw.decode("utf-8", "replace").encode("utf-8")
    return raw


def parse(raw: bytes, suffix: str) -> Parsed:
    """The triangles of a file's bytes; `suffix` its format (`obj`, `ply`, ...).

    Raises
    ------
    MeshFileError
        when trimesh is missing, cannot read the bytes, or they hold no usable triangles.
    """
    if suffix not in MESH_FORMATS:
        raise MeshFileError(f"unknown mesh format {'.' + suffix if suffix else '(none)'}",
                            "the file name ends in " + ", ".join(f".{f}" for f in MESH_FORMATS))
    raw = _check_declared(raw, suffix)  # before trimesh's memory is spent
    try:
        import trimesh
    except ImportError:
        raise MeshFileError("reading a mesh file needs trimesh, which is not installed",
                            TRIMESH_HINT) from None
    try:
        # force="scene": a Scene keeps each geometry's own vertex normals (force="mesh"
        # concatenates and drops them); no resolver: nothing the file names is opened
        scene = trimesh.load(io.BytesIO(raw), file_type=suffix, force="scene", process=False)
        parts = [_part(scene, node) for node in scene.graph.nodes_geometry]
    except MeshFileError:
        raise
    except Exception as error:  # trimesh raises anything from ValueError to IndexError
        hint = ("a .gltf's buffers must be embedded (data: URIs); or export .glb"
                if suffix == "gltf" else "is it a valid, complete file of that format?")
        raise MeshFileError(f"trimesh cannot read it as .{suffix}: "
                            f"{type(error).__name__}: {str(error)[:200]}", hint) from None
    parts = [p for p in parts if p is not None and len(p.triangles)]
    if not parts:
        raise MeshFileError("the file has no triangles",
                            "a mesh needs faces; points and lines alone are not drawn")
    base = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    positions = np.concatenate([p.positions for p in parts])
    triangles = np.concatenate([p.triangles + b for p, b in zip(parts, base, strict=True)])
    normals = (np.concatenate([p.normals for p in parts])
               if all(p.normals is not None for p in parts) else None)  # fmt: skip
    if not np.isfinite(positions).all():
        raise MeshFileError("the file has vertices that are not finite (NaN or infinity)")
    if np.abs(positions).max() > EXTENT:
        raise MeshFileError(f"a vertex is beyond +-{EXTENT:g}", "float32 would overflow")
    if normals is not None and not np.isfinite(normals).all():
        normals = None  # unusable: computed instead
    return Parsed(positions, triangles, normals)


def _part(scene: object, node: str) -> Parsed | None:
    """One node's geometry in the scene's space, or None for one without triangles."""
    transform, name = scene.graph[node]
    g = scene.geometry[name]
    faces = getattr(g, "faces", None)
    if faces is None or len(faces) == 0:
        return None
    m = np.asarray(transform, dtype=np.float64)
    p = np.asarray(g.vertices, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]
    tri = np.asarray(faces, dtype=np.int64)
    if tri.ndim != 2 or tri.shape[1] != 3 or tri.min() < 0 or tri.max() >= len(p):
        raise MeshFileError("the file's faces index vertices it does not have")
    n = None
    if "vertex_normals" in g._cache:  # given by the file (reading .vertex_normals computes)
        n = np.asarray(g._cache["vertex_normals"], dtype=np.float64)
        n = n @ np.linalg.inv(m[:3, :3]) if n.shape == p.shape else None  # M^-T n, as rows
    if np.linalg.det(m[:3, :3]) < 0:
        tri = tri[:, ::-1]
    return Parsed(p, tri, n)


EXTENT = 1e30  # as shape.EXTENT_LIMIT: float32 vertices stay finite


def build(parsed: Parsed, normals: str, fit: float | None,
          dtype: DTypeLike = np.float32) -> Mesh:  # fmt: skip
    """The mesh of a parsed file with `normals` computed as the mode says and scaled by
    `fit`: about the centre of its bounding box (which stays put), so that the vertex
    farthest from that centre is `fit` from it."""
    p, tri, n = parsed.positions, parsed.triangles, parsed.normals
    welded_p, welded_tri = weld(p, tri)
    if fit is not None:
        centre = (welded_p.min(axis=0) + welded_p.max(axis=0)) / 2
        radius = float(np.linalg.norm(welded_p - centre, axis=1).max())
        if radius == 0:
            raise MeshFileError("every vertex is at one point: fit cannot scale it")
        p = centre + (p - centre) * (fit / radius)
        welded_p = centre + (welded_p - centre) * (fit / radius)
    closed = is_closed(welded_p, welded_tri)
    if normals == "file" and n is not None:
        out = Mesh(p.astype(dtype), unit(n).astype(dtype), tri.astype(np.uint32), closed)
        return out
    if normals == "faceted":
        base = Mesh(welded_p.astype(dtype), np.zeros_like(welded_p, dtype=dtype),
                    welded_tri.astype(np.uint32), closed)  # fmt: skip
        return with_normal_mode(base, "faceted")
    weights = area_weighted if normals == "area_weighted" else angle_weighted
    vn = weights(welded_p, welded_tri)
    return Mesh(welded_p.astype(dtype), vn.astype(dtype), welded_tri.astype(np.uint32), closed)


def weld(p: np.ndarray, tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices at exactly equal positions made one, unreferenced ones dropped: positions
    (V', 3) and triangles (T, 3) int64."""
    corners = p[tri.reshape(-1)] + 0.0  # + 0.0: -0.0 becomes 0.0, equal bytes for unique
    unique, inverse = np.unique(corners, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1, 3).astype(np.int64)


def unit(n: np.ndarray) -> np.ndarray:
    """Rows normalised; zero rows stay zero."""
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def _sum_at(count: int, tri: np.ndarray, per_corner: np.ndarray) -> np.ndarray:
    """(count, 3): each vertex's sum of `per_corner` (T, 3 corners, 3) over its corners."""
    out = np.zeros((count, 3))
    for k in range(3):
        np.add.at(out, tri[:, k], per_corner[:, k])
    return out


def _face_cross(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(T, 3): (b - a) x (c - a), twice each triangle's area along its normal."""
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    return np.cross(b - a, c - a)


def _fallback(n: np.ndarray) -> np.ndarray:
    """Unit rows; a vertex whose faces cancel (or are all degenerate) gets (0, 0, 1), the
    normal OpenGL assumes."""
    out = unit(n)
    out[np.linalg.norm(n, axis=1) == 0] = (0.0, 0.0, 1.0)
    return out


def area_weighted(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(V, 3) unit vertex normals: the faces' normals weighted by their areas."""
    cross = _face_cross(p, tri)
    return _fallback(_sum_at(len(p), tri, np.repeat(cross[:, None, :], 3, axis=1)))


def angle_weighted(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(V, 3) unit vertex normals: the faces' unit normals weighted by their angles at the
    vertex (Thuermer and Wuethrich 1998)."""
    faces = unit(_face_cross(p, tri))
    corners = np.empty((len(tri), 3, 3))
    for k in range(3):
        a, b, c = p[tri[:, k]], p[tri[:, (k + 1) % 3]], p[tri[:, (k + 2) % 3]]
        e1, e2 = b - a, c - a
        angle = np.arctan2(np.linalg.norm(np.cross(e1, e2), axis=1),
                           np.einsum("ij,ij->i", e1, e2))  # fmt: skip
        corners[:, k] = faces * angle[:, None]
    return _fallback(_sum_at(len(p), tri, corners))


def is_closed(p: np.ndarray, tri: np.ndarray) -> bool:
    """Whether trimesh finds the welded mesh watertight and consistently wound, enclosing a
    positive volume (outward faces): only then may back faces be culled."""
    import trimesh

    t = trimesh.Trimesh(vertices=p, faces=tri, process=False)
    return bool(t.is_watertight and t.is_winding_consistent and t.volume > 0)


# Built meshes by (path, digest, normals, fit): the load builds the mesh, the renderer takes it.
_BUILT: OrderedDict[tuple, Mesh] = OrderedDict()
CACHED = 2


def load(path: str | Path, raw: bytes, normals: str, fit: float | None) -> tuple[Mesh, bool]:
    """The mesh of the file at `path` whose bytes are `raw` (read by the scene's check),
    cached under its shape's key, and whether the file gave vertex normals."""
    parsed = parse(raw, Path(path).suffix.lower().lstrip("."))
    mesh = build(parsed, normals, fit, np.float64)
    key = (str(path), digest(raw), normals, fit)
    _BUILT[key] = mesh
    while len(_BUILT) > CACHED:
        _BUILT.popitem(last=False)
    return mesh, parsed.normals is not None


def mesh(shape: MeshFile, max_bytes: int, dtype: DTypeLike = np.float32) -> Mesh:
    """The mesh of a `shape: mesh`, as loading built it; read again (at most `max_bytes`)
    only when it is no longer cached (MeshFileError if the file changed since: reload the
    scene)."""
    key = (shape.file, shape.digest, shape.normals, shape.fit)
    built = _BUILT.get(key)
    if built is None:
        try:
            raw = read_regular(shape.file, max_bytes, "mesh", "")
        except Unreadable as error:
            raise MeshFileError(f"{shape.file}: {error.message}", error.hint) from None
        if shape.digest and digest(raw) != shape.digest:
            raise MeshFileError(f"{shape.file} changed since the scene was loaded",
                                "reload the scene")
        built, _ = load(shape.file, raw, shape.normals, shape.fit)
    return Mesh(built.positions.astype(dtype), built.normals.astype(dtype), built.triangles,
                built.closed)

