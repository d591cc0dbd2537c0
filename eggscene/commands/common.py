"""Arguments and loading shared by the subcommands that take a scene."""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from typing import BinaryIO, TextIO

from eggscene.config.loader import load_scene, shown
from eggscene.errors import BuildError, Problem, SceneError
from eggscene.files import Unwritable, check_output, write_atomically
from eggscene.scene import SAMPLES, WINDOW_SIZES, Scene


def add_scene_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", help="a scene file (YAML, see docs/scene-format.md)")
    add_set_argument(parser)


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY.PATH=VALUE",
        help="override a value, e.g. lights.blue.orbit.azimuth=90 (value parsed as YAML; "
        "repeatable)",
    )


def add_samples_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--samples", type=samples_count, metavar="N",
        help=f"multisampling: {', '.join(map(str, SAMPLES))} samples a pixel (default: the "
        "scene's window.samples, 0 unless it says)",
    )  # fmt: skip


def samples_count(text: str) -> int:
    """One of `SAMPLES`, for --samples."""
    if text.strip() not in {str(n) for n in SAMPLES}:
        raise argparse.ArgumentTypeError(
            f"expected one of {', '.join(map(str, SAMPLES))}, not {text!r}"
        )
    return int(text)


def with_samples(overrides: list[str], samples: int | None) -> list[str]:
    """`overrides` with --samples as the last `window.samples=N` (so that it wins over a
    --set of the same key), unchanged when --samples is not given."""
    return overrides if samples is None else [*overrides, f"window.samples={samples}"]


def load_or_report(path: str, overrides: list[str]) -> Scene | None:
    """The scene at `path` (its warnings printed to stderr), or None after printing its
    problems to stderr."""
    try:
        scene = load_scene(path, overrides=overrides)
    except SceneError as error:
        print(error, file=sys.stderr)
        return None
    print_warnings(scene)
    return scene


def inputs(scene: Scene, path: str | None = None) -> list[str]:
    """The files a command read for `scene` (the scene file at `path`, its mesh files, its
    lighting function: `Scene.files`): what no output may replace
    (`eggscene.files.check_output`)."""
    found = [str(scene.source)] if scene.source is not None else ([path] if path else [])
    return found + scene.files()


def refuse_output(prog: str, output: str, scene: Scene, path: str | None = None,
                  new_folder: bool = False) -> bool:  # fmt: skip
    """Whether `output` must not be written for `scene` (said on stderr): it is one of the
    scene's `inputs`, a folder, or in a folder that does not exist (and is not made)."""
    try:
        check_output(output, inputs(scene, path), new_folder)
    except Unwritable as error:
        print(f"{prog}: {error.message}", file=sys.stderr)
        return True
    return False


def is_shader_exception(error: BaseException) -> bool:
    """pyglet's ShaderException (its own shaders, the HUD's text, or ours) derives from
    BaseException, not Exception, so that `except Exception` lets it through as a traceback.
    Told by name: pyglet.graphics may only be imported in eggscene.gl."""
    return any(cls.__name__ == "ShaderException" for cls in type(error).__mro__)


def one_line(error: BaseException) -> str:
    """`Type: first line of the message`: a GL failure as one line of output."""
    lines = [line.strip() for line in str(error).strip().splitlines() if line.strip()]
    return f"{type(error).__name__}: {lines[0]}" if lines else type(error).__name__


def warning_line(problem: Problem) -> str:
    """`FILE:LINE:COL: KEY.PATH: warning: message (hint)` (`Problem.as_warning`)."""
    return problem.as_warning()


def print_warnings(scene: Scene, file: TextIO | None = None) -> int:
    """Print each of the scene's warnings, one a line, to `file` (stderr); how many."""
    for problem in scene.warnings:
        print(warning_line(problem), file=file or sys.stderr)
    return len(scene.warnings)


def parse_size(text: str) -> tuple[int, int]:
    """`WxH` -> (W, H), for --size."""
    try:
        w, h = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT, e.g. 800x600, not {text!r}"
        ) from None
    low, high = WINDOW_SIZES
    if not (low <= w <= high and low <= h <= high):
        raise argparse.ArgumentTypeError(f"size {w}x{h} out of range: each side {low}..{high}")
    return w, h


# A negative number in any float form (-1e308, -.5, -5), so that `--time -1e308` is a value:
# argparse's own pattern knows only -5 and -0.5, and takes the rest for an option.
NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def accept_negative_numbers(parser: argparse.ArgumentParser) -> None:
    """Let `parser`'s options take negative numbers in exponent form as values."""
    parser._negative_number_matcher = NEGATIVE_NUMBER  # argparse's hook for this


def finite_float(text: str) -> float:
    """A finite number, for --time and the like: nan, inf and 1e400 (inf) are refused."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, not {text!r}")
    return value


# Output file extension -> (Pillow format, save options). Lossless where the format allows.
IMAGE_FORMATS: dict[str, tuple[str, dict[str, object]]] = {
    ".png": ("PNG", {}),
    ".jpg": ("JPEG", {"quality": 95}),
    ".jpeg": ("JPEG", {"quality": 95}),
    ".webp": ("WEBP", {"lossless": True}),
    ".bmp": ("BMP", {}),
    ".tif": ("TIFF", {}),
    ".tiff": ("TIFF", {}),
}


def image_format(path: str) -> str:
    """The Pillow format for writing `path`, from its extension (any case); ValueError saying
    which extension and which ones are supported."""
    suffix = os.path.splitext(path)[1]
    if suffix.lower() in IMAGE_FORMATS:
        return IMAGE_FORMATS[suffix.lower()][0]
    supported = ", ".join(IMAGE_FORMATS)
    if not suffix:
        raise ValueError(f"{path!r} has no extension to tell the image format ({supported})")
    raise ValueError(f"cannot write {suffix!r} images; the extension must be one of {supported}")


def output_image(text: str) -> str:
    """An image path whose extension names a format we write, for -o (a usage error, exit
    status 2, before anything is loaded or drawn)."""
    try:
        image_format(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return text


def save_image(image: object, path: str, prog: str, srgb: bool = False,
               inputs: Sequence[str] = ()) -> int:  # fmt: skip
    """Write `image` ((H, W, 3) uint8) to `path` in the format of its extension and say so on
    stdout; on failure say why on stderr. The exit status: 0; 2 for an extension that names no
    format we write; 1 when the file could not be written. `srgb`: the values are sRGB-encoded
    (`output.encoding: srgb`), which a PNG says with its sRGB chunk (rendering intent 0,
    perceptual), so that a viewer that manages colour shows them as they are. `inputs`: the
    files the command read, which it refuses to replace (`files.check_output`)."""
    from PIL import Image, PngImagePlugin

    try:
        image_format(path)
    except ValueError as error:
        print(f"{prog}: {error}", file=sys.stderr)
        return 2
    format_, options = IMAGE_FORMATS[os.path.splitext(path)[1].lower()]
    if srgb and format_ == "PNG":
        info = PngImagePlugin.PngInfo()
        info.add(b"sRGB", b"\x00")
        options = {**options, "pnginfo": info}
    try:
        def write(file: BinaryIO) -> None:
            Image.fromarray(image).save(file, format=format_, **options)

        write_atomically(path, write, inputs)
    except Unwritable as error:  # its inputs were refused before the work (status 2)
        print(f"{prog}: cannot write {shown(path)}: {error.message}", file=sys.stderr)
        return 1
    except (OSError, KeyError) as error:  # KeyError: a Pillow built without this format
        print(f"{prog}: cannot write {shown(path)}: {error}", file=sys.stderr)
        return 1
    height, width = image.shape[:2]
    print(f"{shown(path)}: {width}x{height}")
    return 0


def guarded_gl(prog: str, draw: Callable[[], object], hint: str = "") -> tuple[int, object]:
    """(0, draw()), or (1, None) after one line on stderr saying why the GL could not draw
    (no EGL, a shader the driver refused, any other GL failure); `hint` ends the line where
    there is something else to try. pyglet's ShaderException is a BaseException."""
    from eggscene.gl.headless import HeadlessUnavailable, TooManySamples
    from eggscene.shading.program import ShaderError

    try:
        return 0, draw()
    except BuildError as error:  # not the GL's fault: a mesh that cannot be built
        print(f"{prog}: {error}", file=sys.stderr)
    except HeadlessUnavailable as error:
        print(f"{prog}: no offscreen OpenGL: {error}{hint}", file=sys.stderr)
    except TooManySamples as error:
        print(f"{prog}: {error}", file=sys.stderr)
    except ShaderError as error:
        print(f"{prog}: {error}", file=sys.stderr)
    except Exception as error:  # any other GL failure (no context, out of memory...)
        print(f"{prog}: OpenGL failed: {one_line(error)}{hint}", file=sys.stderr)
    except BaseException as error:
        if not is_shader_exception(error):
            raise
        print(f"{prog}: the driver refused a shader: {one_line(error)}", file=sys.stderr)
    return 1, None


def strict_json(value: object) -> object:
    """`value` as strict JSON's values: every non-finite number as null (JSON has no NaN or
    Infinity; Python's json writes them and strict parsers refuse the document), numpy
    scalars as Python numbers, keys as strings. Every `--json` output goes through it."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, str | bytes):  # numpy scalars
        return strict_json(value.item())
    return value
