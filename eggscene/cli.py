"""The `eggscene` command line: one subcommand per module in `eggscene.commands`.

Subcommand modules are imported only when chosen, so `eggscene check` never imports pyglet.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from eggscene import __version__
from eggscene.errors import BuildError

# name -> (module, one-line help); each module has add_arguments(parser) and run(args) -> int.
COMMANDS = {
    "check": ("eggscene.commands.check", "validate scene files and print their problems"),
    "render": ("eggscene.commands.render", "draw a scene headless to an image file"),
    "shader": ("eggscene.commands.shader", "print the GLSL program a scene gets"),
    "run": ("eggscene.commands.run", "open a window with the scene; the mouse moves the lights"),
    "export": ("eggscene.commands.export", "write the drawn meshes to .obj / .ply / .stl / .glb"),
    "explain": ("eggscene.commands.explain", "why a pixel has its colour, term by term"),
    "normals": (
        "eggscene.commands.normals",
        "check the normals each object draws against the exact ones",
    ),
    "grade": ("eggscene.commands.grade",
              "grade students' light_term files (lighting.function), naming each mistake"),
    "schema": (
        "eggscene.commands.schema",
        "print the scene format as a JSON Schema, or (--markdown) its reference",
    ),
    "scenes": ("eggscene.commands.scenes", "list the example scenes, or copy them into a folder"),
    "docs": ("eggscene.commands.docs", "print where the scene format's reference is installed"),
}

# Where every key of a scene file is described; the subcommands that read one say so too.
FORMAT_REFERENCE = "docs/scene-format.md"
# Printed as written (not re-wrapped: argparse would break the path at its hyphen).
FORMAT_EPILOG = (
    "Scene file format (every key, its type, range, default): `eggscene docs` prints where\n"
    f"it is installed ({FORMAT_REFERENCE} in the repository); example scenes to start\n"
    "from: `eggscene scenes` lists them, `eggscene scenes DIR` copies them into DIR."
)

# The status of a command whose output was closed early (`eggscene shader S | head`): what the
# shell reports for a program ended by SIGPIPE, 128 + 13, as `yes | head` gives.
EXIT_BROKEN_PIPE = 141


def build_parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    parser = argparse.ArgumentParser(
        prog="eggscene",
        description="Config-driven Phong lighting scenes on pyglet.",
        epilog=FORMAT_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    parsers = {
        # Every subcommand reads scene files, so each one's --help points at their format.
        name: sub.add_parser(
            name,
            help=text,
            description=text,
            epilog=FORMAT_EPILOG,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        for name, (_, text) in COMMANDS.items()
    }
    return parser, parsers


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; its exit status.

    A reader that stops early (`| head`) closes stdout under us: the next write raises
    BrokenPipeError. Then stdout is pointed at /dev/null, so that the interpreter's last flush
    at exit does not raise again, and the status is 141 as for a program ended by SIGPIPE
    (Python ignores SIGPIPE, see "Note on SIGPIPE" in the `signal` module's documentation).
    """
    _never_fail_to_print()
    try:
        try:
            status = _main(argv)
        except SystemExit:  # argparse's --help, --version and usage errors print, then exit
            sys.stdout.flush()
            raise
        sys.stdout.flush()  # here, not at exit, so that a closed pipe is seen here
        return status
    except BrokenPipeError:
        _discard_stdout()
        return EXIT_BROKEN_PIPE


def _main(argv: Sequence[str] | None) -> int:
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
    except BuildError as error:  # a shape that loaded but cannot be built: said, not a trace
        print(f"eggscene {args.command}: {error}", file=sys.stderr)
        return 1


def _never_fail_to_print() -> None:
    """Let stdout and stderr show any text: a file name that is not UTF-8 reaches us as lone
    surrogates, which a strict UTF-8 stdout refuses to encode (a crash after the work was
    done). Such characters are printed as \\xNN escapes instead."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # a stream that cannot change its encoding
                pass


def _discard_stdout() -> None:
    """Point file descriptor 1 at /dev/null (when stdout is a real file: not under capture)."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)
