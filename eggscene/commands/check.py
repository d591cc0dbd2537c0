"""`eggscene check FILE... [--strict]`: validate scenes without any GL in this process (pyglet
is never imported); --strict makes warnings errors. A scene with `lighting.function` has its
program compiled in a worker process (`eggscene.gl.compile_check`), where an offscreen
OpenGL can be made: the student's compile errors are located in their file, as `render` says
them."""

from __future__ import annotations

import argparse
import os
import sys

from eggscene.commands.common import add_set_argument, print_warnings, shown
from eggscene.config.loader import load_scene, load_scene_bytes, read_stream_bytes
from eggscene.errors import SceneError
from eggscene.gl.compile_check import compile_function


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="scene files to validate (YAML, see docs/scene-format.md); - reads standard "
        "input",
    )
    add_set_argument(parser)
    parser.add_argument(
        "--strict",
        action="store_true",
        help="treat warnings as errors: a file with any is not ok (exit status 1)",
    )


def run(args: argparse.Namespace) -> int:
    """0 when every file is valid (warnings allowed, unless --strict), else 1. Errors and
    warnings go to stderr, each file found ok to stdout."""
    status = 0
    for path in args.files:
        raw = None
        try:
            if path == "-":  # asked for: standard input, read to its end (bounded)
                raw = read_stream_bytes(sys.stdin.buffer, "<stdin>")
                scene = load_scene_bytes(raw, "<stdin>", overrides=args.overrides)
            else:
                scene = load_scene(path, overrides=args.overrides)
        except SceneError as error:
            print(error, file=sys.stderr)
            status = 1
            continue
        warnings = print_warnings(scene)
        if scene.lighting.function and not _compiles(path, scene.lighting.function, raw, args):
            status = 1
            continue
        if scene.window.samples:  # valid here; the driver's own limit needs a context
            print(f"{shown(path)}: note: window.samples {scene.window.samples} is within the "
                  "format's range; the GPU's limit (GL_MAX_SAMPLES, 4 on llvmpipe) is known "
                  "only when drawing: render and run say so if it is lower", file=sys.stderr)
        if warnings and args.strict:
            status = 1
        elif warnings:
            print(f"{shown(path)}: ok, {warnings} warning{'s' if warnings > 1 else ''}")
        else:
            print(f"{shown(path)}: ok")
    return status


def _compiles(path: str, function: str, raw: bytes | None, args: argparse.Namespace) -> bool:
    """Whether the scene's program compiles with the student's function (True, after a note,
    when it could not be compiled here); its located error on stderr when not."""
    compiled = compile_function(path, args.overrides, None if raw is None else raw.decode())
    name = os.path.basename(function)
    if compiled.status == "error":
        print(compiled.message, file=sys.stderr)
    elif compiled.status == "failed":
        print(f"{shown(path)}: lighting.function {name}: {compiled.message}", file=sys.stderr)
    elif compiled.status == "no-gl":
        print(f"{shown(path)}: note: lighting.function {name} was not compiled: "
              f"{compiled.message}", file=sys.stderr)
    return compiled.status in ("ok", "no-gl")
