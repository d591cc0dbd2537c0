"""`eggscene export SCENE -o page.html [--set ...]`: the scene as one self-contained page.

The scene is loaded and validated as for every command, so a broken scene is refused with
its located errors and no page is written; the page is written through the one atomic
writer, never over the scene file itself.
"""

from __future__ import annotations

import argparse
import sys

from eggscene.commands.common import load_or_report
from eggscene.files import Unwritable, same_file, write_atomically

PROG = "eggscene export"


def run(args: argparse.Namespace) -> int:
    """Write the page for `args.scene` (with `args.overrides`) to `args.output`."""
    from eggscene.web.page import page_html

    if same_file(args.scene, args.output):
        print(f"{PROG}: {args.output} is the scene file itself; choose another output",
              file=sys.stderr)  # fmt: skip
        return 2
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    if scene.lighting.function:
        # the page's WebGL2 program does not yet draw a student's light_term (it drew black):
        # refused rather than a page that shows another formula or nothing
        print(f"{PROG}: the web page cannot draw lighting.function yet; render it with "
              "`eggscene render` or open it with `eggscene run`", file=sys.stderr)
        return 1
    data = page_html(scene).encode("utf-8")
    try:
        write_atomically(args.output, lambda f: f.write(data))
    except Unwritable as error:
        print(f"{PROG}: cannot write {args.output}: {error.message}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"{PROG}: cannot write {args.output}: {error.strerror or error}", file=sys.stderr)
        return 1
    width, height = scene.window.size
    print(f"{args.output}: {len(data):,} bytes, {width}x{height}, WebGL2, nothing fetched",
          file=sys.stderr)  # fmt: skip
    return 0
