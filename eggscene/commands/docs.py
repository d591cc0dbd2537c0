"""`eggscene docs`: where the scene format's reference is (every key, its type, range and
default), as installed; `--schema` for its JSON Schema."""

from __future__ import annotations

import argparse

from eggscene import resources


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--schema", action="store_true",
                        help="the JSON Schema's path instead (for an editor's $schema)")


def run(args: argparse.Namespace) -> int:
    print(resources.schema() if args.schema else resources.format_reference())
    return 0
