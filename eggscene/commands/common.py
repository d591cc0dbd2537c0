"""Arguments and loading shared by the subcommands that take a scene."""

from __future__ import annotations

import argparse
import math
import sys

from eggscene.config.loader import load_scene
from eggscene.errors import SceneError
from eggscene.scene import WINDOW_SIZES, Scene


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


def load_or_report(path: str, overrides: list[str]) -> Scene | None:
    """The scene at `path`, or None after printing its problems to stderr."""
    try:
        return load_scene(path, overrides=overrides)
    except SceneError as error:
        print(error, file=sys.stderr)
        return None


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


def finite_float(text: str) -> float:
    """A finite number, for --time and the like: nan, inf and 1e400 (inf) are refused."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, not {text!r}")
    return value


def save_png(image: object, path: str, prog: str) -> int:
    """Write `image` ((H, W, 3) uint8) to `path` as PNG and say so on stdout; on failure say
    why on stderr. The exit status: 0, or 1 when it could not be written."""
    from PIL import Image

    try:
        Image.fromarray(image).save(path, format="PNG")
    except OSError as error:
        print(f"{prog}: cannot write {path}: {error}", file=sys.stderr)
        return 1
    height, width = image.shape[:2]
    print(f"{path}: {width}x{height}")
    return 0
