"""`eggscene render SCENE -o OUT.png`: draw a scene headless (EGL) and write an image, in the
format of its extension (png, jpg / jpeg, webp, bmp, tif / tiff)."""

from __future__ import annotations

import argparse
import sys

from eggscene.commands.common import (
    accept_negative_numbers,
    add_scene_argument,
    finite_float,
    is_shader_exception,
    load_or_report,
    one_line,
    output_image,
    parse_size,
    same_file,
    save_image,
    shown,
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scene_argument(parser)
    accept_negative_numbers(parser)  # --time -1e308
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        type=output_image,
        metavar="OUT.png",
        help="image to write, in the format of its extension: png, jpg / jpeg, webp, bmp, "
        "tif / tiff",
    )
    parser.add_argument(
        "--size", type=parse_size, metavar="WxH", help="image size (default: the window size)"
    )
    parser.add_argument(
        "--time", type=finite_float, default=0.0, metavar="T", help="animation time in seconds"
    )


def run(args: argparse.Namespace) -> int:
    if same_file(args.output, args.scene):  # the picture would overwrite the scene file
        print(f"eggscene render: the output {shown(args.output)} is the scene file "
              f"{shown(args.scene)}; write the image elsewhere", file=sys.stderr)  # fmt: skip
        return 2
    scene = load_or_report(args.scene, args.overrides)
    if scene is None:
        return 1
    # Imported here: loading pyglet is only worth it once the scene is known to be good.
    from eggscene.gl.headless import HeadlessUnavailable, render
    from eggscene.shading.program import ShaderError

    try:
        image = render(scene, size=args.size, time=args.time)
    except HeadlessUnavailable as error:
        print(f"eggscene render: no offscreen OpenGL: {error}", file=sys.stderr)
        return 1
    except ShaderError as error:
        print(f"eggscene render: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # any other GL failure (no context, out of memory...)
        print(f"eggscene render: OpenGL failed: {one_line(error)}", file=sys.stderr)
        return 1
    except BaseException as error:
        if not is_shader_exception(error):
            raise
        print(f"eggscene render: the driver refused a shader: {one_line(error)}",
              file=sys.stderr)  # fmt: skip
        return 1
    return save_image(image, args.output, "eggscene render")
