"""`eggscene export SCENE -o page.html [--set ...]`: the scene as one self-contained page.

The scene is loaded and validated as for every command, so a broken scene is refused with
its located errors and no page is written (so is a `lighting.function` that the page's
GLSL ES 3.00 cannot compile: `eggscene.web.function`); the page is written through the one atomic
writer, never over the scene file itself.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from eggscene.commands.common import load_or_report
from eggscene.files import Unwritable, same_file, write_atomically
from eggscene.shading.assemble import ShaderSource
from eggscene.shading.program import ShaderError

PROG = "eggscene export"


def _es_compiler() -> Callable[[ShaderSource], None] | None:
    """The headless context's compiler of the page's GLSL ES stages (the student's function
    is checked at export, its errors located in their file); None, said on stderr, where
    there is no offscreen OpenGL: the page then shows the browser's compile error, if any."""
    from eggscene.gl import headless

    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        print(f"{PROG}: warning: lighting.function not compiled here (no offscreen OpenGL: "
              f"{error}); the page shows the browser's compile error, if any", file=sys.stderr)
        return None
    from eggscene.gl.program import check_compiles

    return check_compiles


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
    check = _es_compiler() if scene.lighting.function else None
    try:
        data = page_html(scene, check).encode("utf-8")
    except ShaderError as error:
        print(f"{PROG}: {error}", file=sys.stderr)
        return 1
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
