"""The `eggscene` command line: one subcommand per module in `eggscene.commands`.

Subcommand modules are imported only when chosen, so `eggscene check` never imports pyglet.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

# name -> (module, one-line help); each module has add_arguments(parser) and run(args) -> int.
COMMANDS = {
    "check": ("eggscene.commands.check", "validate scene files and print their problems"),
    "render": ("eggscene.commands.render", "draw a scene headless to a PNG file"),
    "shader": ("eggscene.commands.shader", "print the GLSL program a scene gets"),
    "run": ("eggscene.commands.run", "open a window with the scene; the mouse moves the lights"),
}


def build_parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    parser = argparse.ArgumentParser(
        prog="eggscene", description="Config-driven Phong lighting scenes on pyglet."
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    parsers = {
        name: sub.add_parser(name, help=text, description=text)
        for name, (_, text) in COMMANDS.items()
    }
    return parser, parsers


def main(argv: Sequence[str] | None = None) -> int:
    parser, parsers = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    # Only the chosen subcommand's module is imported (and only it adds its arguments).
    chosen = next((a for a in argv if not a.startswith("-")), None)
    if chosen in COMMANDS:
        module = importlib.import_module(COMMANDS[chosen][0])
        module.add_arguments(parsers[chosen])
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(module.run(args))
    except KeyboardInterrupt:
        return 130
