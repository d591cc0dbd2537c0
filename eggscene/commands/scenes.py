"""`eggscene scenes [DIR]`: the example scenes that come with eggscene, listed, or copied into
DIR to start from (with the schema beside them, so that an editor still checks them)."""

from __future__ import annotations

import argparse
import os
import sys

from eggscene import resources
from eggscene.commands.common import shown, write_atomically
from eggscene.files import Unreadable, read_regular

PROG = "eggscene scenes"
LIMIT = 1 << 20  # bytes: a shipped example or the schema is tens of kilobytes
# The modeline the repository's scenes carry, and what a copy beside its schema needs.
SCHEMA_LINE = f"$schema=../docs/{resources.SCHEMA}"
SCHEMA_BESIDE = f"$schema={resources.SCHEMA}"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "folder", nargs="?", metavar="DIR",
        help="copy the examples (and the schema their first line names) into DIR, made if "
        "missing; files already there are kept. Without DIR: print the examples' paths",
    )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    scenes = resources.example_scenes()
    if args.folder is None:
        for path in scenes:
            print(path)
        return 0
    try:
        os.makedirs(args.folder, exist_ok=True)
    except OSError as error:
        print(f"{PROG}: cannot make {shown(args.folder)}: {error.strerror}", file=sys.stderr)
        return 1
    status = 0
    for source in [*scenes, resources.schema()]:
        target = os.path.join(args.folder, source.name)
        if os.path.lexists(target):
            print(f"{shown(target)}: already there, kept")
            continue
        try:
            data = read_regular(source, LIMIT, "shipped", "reinstall eggscene")
        except Unreadable as error:
            print(f"{PROG}: {source}: {error.message}", file=sys.stderr)
            status = 1
            continue
        if source.suffix == ".yaml":
            data = data.replace(SCHEMA_LINE.encode(), SCHEMA_BESIDE.encode(), 1)
        try:
            write_atomically(target, lambda f, d=data: f.write(d))
        except OSError as error:
            print(f"{PROG}: cannot write {shown(target)}: {error.strerror}", file=sys.stderr)
            status = 1
            continue
        print(target)
    return status
