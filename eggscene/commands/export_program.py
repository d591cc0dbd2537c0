"""`eggscene export SCENE -o lab.c | lab.py`: the `.c` / `.py` branch of `eggscene export`.

Loads the scene, describes its OpenGL 1.x program (`gl1.describe`), says once per key on
stderr what OpenGL 1.x cannot do (the program's header says it too), and writes the program
through the project's atomic writer. A key the export cannot carry is one line naming it and
why, exit status 1, and no file; an output that is one of the scene's own files is refused
(exit status 2).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

from eggscene.commands.common import load_or_report
from eggscene.config.loader import shown
from eggscene.export import gl1, shapes
from eggscene.files import Unwritable, same_file, write_atomically

PROGRAMS = ("c", "py")  # the suffixes of the programs `eggscene export` writes
PROG = "eggscene export"


def writer(kind: str):  # noqa: ANN201
    """The module writing a program of suffix `kind` (`write(program, output) -> str`)."""
    if kind == "c":
        from eggscene.export import c

        return c
    from eggscene.export import pyopengl

    return pyopengl


def run(args: argparse.Namespace, kind: str) -> int:
    if getattr(args, "object", None):
        print(f"{PROG}: --object selects meshes for .obj, .ply, .stl and .glb; a .{kind} "
              "program draws the whole scene", file=sys.stderr)  # fmt: skip
        return 2
    if same_file(args.output, args.scene):
        print(f"{PROG}: the output {shown(args.output)} is the scene file "
              f"{shown(args.scene)}; write the program elsewhere", file=sys.stderr)  # fmt: skip
        return 2
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    for item in scene.draw_items():
        for path in shapes.input_files(item.node.shape):
            if same_file(args.output, path):
                print(f"{PROG}: the output {shown(args.output)} is the mesh file of "
                      f"objects.{item.node.name}; write the program elsewhere",
                      file=sys.stderr)  # fmt: skip
                return 2
    try:
        program = gl1.describe(scene, getattr(args, "time", 0.0))
        program = dataclasses.replace(program, source=shown(args.scene))  # as the user wrote it
    except gl1.Refused as refused:
        print(f"{PROG}: {shown(args.scene)}: {refused.key}: cannot be exported to OpenGL "
              f"1.x: {refused.why}", file=sys.stderr)  # fmt: skip
        return 1
    for note in program.notes:
        print(f"{PROG}: {shown(args.scene)}: {note.key}: {note.message}", file=sys.stderr)
    text = writer(kind).write(program, args.output)
    try:
        write_atomically(args.output, lambda f: f.write(text.encode("utf-8")))
    except Unwritable as error:
        print(f"{PROG}: cannot write {shown(args.output)}: {error.message}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"{PROG}: cannot write {shown(args.output)}: {error.strerror or error}",
              file=sys.stderr)  # fmt: skip
        return 1
    if program.notes:
        sets = " ".join(f"--set {s}" for s in program.settings)
        print(f"{PROG}: eggscene render {shown(args.scene)} {sets} draws what the program "
              "draws", file=sys.stderr)  # fmt: skip
    print(f"{shown(args.output)}: {len(scene.draw_items())} objects, "
          f"{len(scene.enabled_lights)} lights", file=sys.stderr)
    return 0
