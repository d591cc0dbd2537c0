"""`eggscene grade FILE.glsl... | --template`: grade students' `light_term` files against the
CPU reference, naming each mistake (`eggscene.grade`); --template prints a starter file."""

from __future__ import annotations

import argparse
import sys

from eggscene.grade.template import template


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="*", metavar="FILE.glsl",
                        help="students' light_term files, each graded on its own")
    parser.add_argument("--template", action="store_true",
                        help="print a starter light_term file, its signature documented, "
                        "and exit")


def run(args: argparse.Namespace) -> int:
    if args.template:
        sys.stdout.write(template())
        return 0
    print("eggscene grade: give FILE.glsl files to grade, or --template", file=sys.stderr)
    return 2
