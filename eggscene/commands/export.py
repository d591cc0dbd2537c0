"""`eggscene export SCENE -o OUT.obj|.ply|.stl|.glb`: write the meshes a scene draws, in world
space at `--time`, with their normals, so that they open in Blender (or load back as
`shape: mesh`).

OBJ is written here (`o NAME` per object, `v`, `vn`, `f v//vn`; numbers with 9 significant
digits, which hold a float32 exactly); PLY, STL and GLB go through trimesh (the `mesh`
extra). STL has face normals only, as the format does.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eggscene.commands.common import (
    add_scene_argument,
    finite_float,
    inputs,
    load_or_report,
    refuse_output,
)
from eggscene.files import Unwritable, write_atomically

FORMATS = ("obj", "ply", "stl", "glb", "c", "py")  # .c, .py: eggscene.commands.export_program
TRIMESH_HINT = "pip install 'eggscene[mesh]' (or: pip install trimesh), or write .obj"


@dataclass(frozen=True)
class WorldMesh:
    """One object's mesh in world space: positions (V, 3) and unit normals (V, 3) float64,
    triangles (T, 3) int64, counter-clockwise seen from outside."""

    name: str
    positions: np.ndarray
    normals: np.ndarray
    triangles: np.ndarray


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    parser.add_argument("-o", "--output", required=True, metavar="OUT.obj",
                        help="the file to write, in the format of its extension: "
                        + ", ".join(f".{f}" for f in FORMATS))  # fmt: skip
    parser.add_argument("--object", metavar="NAME", action="append", default=None,
                        help="export only this object (repeatable; default: all)")  # fmt: skip
    parser.add_argument("--time", type=finite_float, default=0.0, metavar="T",
                        help="animation time in seconds (spins), as render --time")  # fmt: skip


def world_meshes(scene: object, time: float = 0.0, names: Iterable[str] | None = None
                 ) -> list[WorldMesh]:  # fmt: skip
    """The scene's drawn meshes in world space: positions by the model matrix, normals by
    its inverse transpose (renormalised), winding reversed under a mirror so it stays
    counter-clockwise seen from outside."""
    from eggscene import geometry

    wanted = None if names is None else set(names)
    out = []
    for item in scene.draw_items(time):
        if wanted is not None and item.node.name not in wanted:
            continue
        mesh = geometry.build(item.node.shape, np.float64)
        m = np.asarray(item.model_matrix, dtype=np.float64)
        p = mesh.positions @ m[:3, :3].T + m[:3, 3]
        n = mesh.normals @ np.linalg.inv(m[:3, :3])  # (M^-T n) as rows
        length = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)
        tri = mesh.triangles.astype(np.int64)
        if np.linalg.det(m[:3, :3]) < 0:
            tri = tri[:, ::-1]
        out.append(WorldMesh(item.node.name, p, n, tri))
    return out


# Characters that end or break a line in a line-based file (OBJ's `o NAME`, a comment).
_LINE_BREAKING = re.compile("[\x00-\x1f\x7f\x85\u2028\u2029]")


def line_safe(name: str) -> str:
    """`name` on one line: each control or line-breaking character as a \\xNN (\\uNNNN)
    escape, so that an object called "a\\nv 0 0 0" cannot add lines (and shift indices)."""
    def escape(match: re.Match[str]) -> str:
        code = ord(match.group())
        return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"

    return _LINE_BREAKING.sub(escape, name)


def write_obj(meshes: Iterable[WorldMesh], stream: object) -> None:
    """Wavefront OBJ: per object `o NAME`, its `v` and `vn` (one normal per vertex, the same
    index) and `f a//a b//b c//c`, indices 1-based and global over the file."""
    stream.write("# eggscene export\n")
    base = 1
    for m in meshes:
        stream.write(f"o {line_safe(m.name)}\n")
        stream.writelines(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in m.positions)
        stream.writelines(f"vn {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in m.normals)
        stream.writelines(f"f {a}//{a} {b}//{b} {c}//{c}\n" for a, b, c in m.triangles + base)
        base += len(m.positions)


def write_trimesh(meshes: list[WorldMesh], path: str, kind: str) -> None:
    import trimesh

    parts = [trimesh.Trimesh(m.positions, m.triangles, vertex_normals=m.normals, process=False)
             for m in meshes]  # fmt: skip
    if kind == "glb":
        data = trimesh.Scene({m.name: t for m, t in zip(meshes, parts, strict=True)}).export(
            file_type="glb")  # fmt: skip
    else:
        # Joined here, not by trimesh.util.concatenate, which drops the normals given (and
        # PLY writes nx ny nz only when asked).
        starts = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
        whole = trimesh.Trimesh(
            np.vstack([m.positions for m in meshes]),
            np.vstack([m.triangles + start for m, start in zip(meshes, starts, strict=True)]),
            vertex_normals=np.vstack([m.normals for m in meshes]), process=False,
        )  # fmt: skip
        options = {"vertex_normal": True} if kind == "ply" else {}
        data = whole.export(file_type=kind, **options)
    write_atomically(path, lambda f: f.write(data if isinstance(data, bytes) else data.encode()))



def run(args: argparse.Namespace) -> int:
    prog = "eggscene export"
    kind = Path(args.output).suffix.lower().lstrip(".")
    if kind == "html":  # the scene as a web page
        from eggscene.commands.export_page import run as run_page

        return run_page(args)
    if kind not in FORMATS:
        print(f"{prog}: cannot tell the format of {args.output!r} from its extension; use "
              + ", ".join(f".{f}" for f in FORMATS), file=sys.stderr)  # fmt: skip
        return 2
    if kind in ("c", "py"):  # the scene as the exercise's program (eggscene.export)
        return importlib.import_module("eggscene.commands.export_program").run(args, kind)
    if kind != "obj":
        try:
            import trimesh  # noqa: F401
        except ImportError:
            print(f"{prog}: .{kind} needs trimesh, which is not installed: {TRIMESH_HINT}",
                  file=sys.stderr)  # fmt: skip
            return 2
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    if refuse_output(prog, args.output, scene, args.scene):  # before the meshes are built
        return 2
    names = [item.node.name for item in scene.draw_items(args.time)]
    missing = [n for n in args.object or () if n not in names]
    if missing:
        print(f"{prog}: no object {', '.join(map(repr, missing))} draws a shape in "
              f"{args.scene}; the scene's are: {', '.join(names)}", file=sys.stderr)  # fmt: skip
        return 2
    meshes = world_meshes(scene, args.time, args.object)
    try:
        if kind == "obj":
            import io

            def obj(f: object) -> None:
                text = io.TextIOWrapper(f, encoding="utf-8", newline="\n")
                write_obj(meshes, text)
                text.flush()
                text.detach()

            write_atomically(args.output, obj, inputs(scene, args.scene))
        else:
            write_trimesh(meshes, args.output, kind)
    except Unwritable as error:
        print(f"{prog}: {error.message}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"{prog}: cannot write {args.output}: {error.strerror or error}", file=sys.stderr)
        return 1
    vertices = sum(len(m.positions) for m in meshes)
    triangles = sum(len(m.triangles) for m in meshes)
    print(f"{args.output}: {len(meshes)} objects, {vertices} vertices, {triangles} triangles",
          file=sys.stderr)  # fmt: skip
    return 0
