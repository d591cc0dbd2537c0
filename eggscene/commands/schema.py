"""`eggscene schema`: the scene format as a JSON Schema, or (`--markdown`) as its reference.

Both are generated from the field tables; docs/eggscene.schema.json and docs/scene-format.md
are this command's output, and `--check FILE` says whether a file is still up to date.
"""

from __future__ import annotations

import argparse
import sys

from eggscene.files import Unreadable, Unwritable, read_regular, write_atomically


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--markdown", action="store_true", help="the format reference (docs/scene-format.md)"
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument("-o", "--output", metavar="FILE", help="write it to FILE, not stdout")
    where.add_argument(
        "--check", metavar="FILE", help="exit 1 if FILE differs from what would be written"
    )


def run(args: argparse.Namespace) -> int:
    if args.markdown:
        from eggscene.config.markdown import markdown

        text = markdown()
    else:
        from eggscene.config.schema import schema_text

        text = schema_text()
    if args.check:
        # the one bounded, regular-file-only reader: /dev/zero, a FIFO, a folder are refused
        limit = 4 * len(text.encode("utf-8")) + 4096  # far past any up-to-date file
        try:
            raw = read_regular(args.check, limit, "schema", "regenerate it with -o")
            current = raw.decode("utf-8")
        except Unreadable as error:
            print(f"{args.check}: {error.message}", file=sys.stderr)
            return 1
        except UnicodeDecodeError:
            current = None  # not UTF-8: not what would be written
        if current != text:
            what = "--markdown " if args.markdown else ""
            print(f"{args.check}: out of date; regenerate with "
                  f"eggscene schema {what}-o {args.check}", file=sys.stderr)  # fmt: skip
            return 1
        print(f"{args.check}: up to date")
        return 0
    if args.output:
        try:
            write_atomically(args.output, lambda f: f.write(text.encode("utf-8")))
        except Unwritable as error:
            print(f"eggscene schema: {error.message}", file=sys.stderr)
            return 1
        except OSError as error:
            print(f"eggscene schema: cannot write {args.output}: {error.strerror or error}",
                  file=sys.stderr)  # fmt: skip
            return 1
        print(f"wrote {args.output}", file=sys.stderr)
        return 0
    sys.stdout.write(text)
    return 0
