"""`eggscene check FILE...`: validate scenes without any GL (pyglet is never imported)."""

from __future__ import annotations

import argparse
import sys

from eggscene.commands.common import add_set_argument
from eggscene.config.loader import load_scene
from eggscene.errors import SceneError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="scene files to validate (YAML, see docs/scene-format.md)",
    )
    add_set_argument(parser)


def run(args: argparse.Namespace) -> int:
    status = 0
    for path in args.files:
        try:
            load_scene(path, overrides=args.overrides)
        except SceneError as error:
            print(error, file=sys.stderr)
            status = 1
        else:
            print(f"{path}: ok")
    return status
