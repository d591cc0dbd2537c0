"""`eggscene render SCENE -o OUT.png`: draw a scene headless (EGL) and write an image, in the
format of its extension (png, jpg / jpeg, webp, bmp, tif / tiff).

With `--frames N` (or `--duration S`) it writes an animation of N frames at `--fps`, frame k
at time `--time + k / fps`: `.gif`, `.apng` (or `.png`), `.webp`, `.mp4` / `.webm` (through
ffmpeg) or one image per frame by a pattern such as `frames/%04d.png`
(`eggscene.commands.animation`)."""

from __future__ import annotations

import argparse
import os
import sys

from eggscene import files
from eggscene.commands import animation
from eggscene.commands.common import (
    accept_negative_numbers,
    add_samples_argument,
    add_set_argument,
    finite_float,
    image_format,
    inputs,
    load_or_report,
    parse_size,
    refuse_output,
    shown,
    with_samples,
)
from eggscene.commands.compare import add_compare_argument, load_sides
from eggscene.commands.draw import PROG, render_scene
from eggscene.files import same_file


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, not {text!r}")
    return value


def positive_float(text: str) -> float:
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, not {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "scenes", nargs="+", metavar="scene",
        help="a scene file (YAML, see docs/scene-format.md; - reads standard input); "
        "several, with -o DIR/, each into DIR/<stem>.png (.gif with --frames)",
    )  # fmt: skip
    add_set_argument(parser)
    add_compare_argument(parser)
    accept_negative_numbers(parser)  # --time -1e308
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT.png",
        help="image to write, in the format of its extension: png, jpg / jpeg, webp, bmp, "
        "tif / tiff; with --frames: gif, apng (or png), webp, mp4 / webm (ffmpeg), or a "
        "pattern such as frames/%%04d.png",
    )
    parser.add_argument(
        "--size", type=parse_size, metavar="WxH", help="image size (default: the window size)"
    )
    add_samples_argument(parser)
    parser.add_argument(
        "--time", type=finite_float, default=0.0, metavar="T",
        help="animation time in seconds (with --frames: the first frame's)",
    )  # fmt: skip
    frames = parser.add_mutually_exclusive_group()
    frames.add_argument("--frames", type=positive_int, metavar="N",
                        help="write an animation of N frames")  # fmt: skip
    frames.add_argument("--duration", type=positive_float, metavar="S",
                        help="write an animation S seconds long (round(S * fps) frames)")
    parser.add_argument("--fps", type=positive_float, default=24.0, metavar="F",
                        help="frames per second of an animation (default 24)")  # fmt: skip
    parser.add_argument(
        "--turn", action="store_true",
        help="an animation of exactly one full turn of what moves (the spins, the lights' "
        "orbit speeds), so that it loops without a jump: --frames N of them (the fps then "
        "N / the turn's seconds), or as many as --fps makes (default)",
    )  # fmt: skip
    parser.add_argument("--jobs", type=positive_int, default=None, metavar="N",
                        help="processes drawing a batch of scenes (default: as many as the "
                        "batch's pixels repay, at most the CPU count; one for a small batch)")
    parser.set_defaults(usage_error=parser.error)


def frame_count(args: argparse.Namespace) -> int | None:
    """How many frames --frames or --duration asks for; None for a still."""
    if args.frames is not None:
        return args.frames
    if args.duration is not None:
        count = args.duration * args.fps  # 1e308 * 1e308 is inf, which round() refuses
        return max(1, round(count)) if count <= animation.MAX_FRAMES else animation.MAX_FRAMES + 1
    return None


def check_output(path: str, frames: int | None, fps: float = 24.0,
                 size: tuple[int, int] | None = None) -> str | None:  # fmt: skip
    """Why `path` cannot be written (a still's image format, an animation's format, frame
    count, rate and memory at `size`), or None: all known before anything is drawn."""
    try:
        if frames is None:
            if "\0" in path:
                raise ValueError(f"the output {path!r} has a null byte, which no file name can")
            image_format(path)
        else:
            animation.check_output(path)
            animation.check_frames(path, frames, fps, size)
    except ValueError as error:
        return str(error)
    return None


def is_batch(args: argparse.Namespace) -> bool:
    """Several scenes, or an output that is a directory (`DIR/`)."""
    return (len(args.scenes) > 1 or args.output.endswith(("/", os.sep))
            or os.path.isdir(args.output))  # fmt: skip


# What `run` assumes for a Namespace made without the parser (older callers, tests).
DEFAULTS = {"frames": None, "duration": None, "fps": 24.0, "jobs": 1, "samples": None,
            "turn": False, "compare": []}


def _usage_error(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def run(args: argparse.Namespace) -> int:
    for name, value in DEFAULTS.items():
        if not hasattr(args, name):
            setattr(args, name, value)
    if not hasattr(args, "scenes"):
        args.scenes = [args.scene]
    if not hasattr(args, "usage_error"):
        args.usage_error = _usage_error
    args.overrides = with_samples(args.overrides, args.samples)
    frames = frame_count(args)
    if args.turn and args.duration is not None:
        args.usage_error("argument --turn: not with --duration: the turn says how long")
    if args.turn and frames is None:
        frames = 0  # an animation; how many frames, once the scene says how long a turn is
    if args.compare and (is_batch(args) or "-" in args.scenes):
        args.usage_error("argument --compare: one scene file at a time (its two sides)")
    if is_batch(args):
        if args.turn:
            args.usage_error("argument --turn: one scene at a time (each turns at its speed)")
        return run_batch(args, frames)
    args.scene = args.scenes[0]
    problem = check_output(args.output, frames, args.fps, args.size)
    if problem is not None:
        args.usage_error(f"argument -o/--output: {problem}")  # exits with status 2
    if args.scene != "-" and same_file(args.output, args.scene):  # it would overwrite the scene
        print(f"{PROG}: the output {shown(args.output)} is the scene file "
              f"{shown(args.scene)}; write the image elsewhere", file=sys.stderr)  # fmt: skip
        return 2
    right = None
    if args.compare:
        sides = load_sides(args.scene, args.overrides, args.compare)
        if sides is None:
            return 1
        scene, right = sides
    else:
        scene = _load_stdin(args.overrides) if args.scene == "-" else load_or_report(
            args.scene, args.overrides)  # fmt: skip
    if scene is None:
        return 1
    fps = args.fps
    if args.turn:
        seconds = scene.turn_seconds()
        if seconds is None:
            print(f"{PROG}: nothing in {shown(args.scene)} moves, so --turn has no turn to "
                  "make: give an object a spin or a light an orbit speed", file=sys.stderr)
            return 2
        frames = args.frames or max(1, round(seconds * args.fps))
        fps = frames / seconds  # frame k at k / fps: the frame after the last is the first
    if not _make_folder(args.output):
        return 1
    pattern = frames is not None and animation.is_pattern(args.output)
    first = args.output % 0 if pattern else args.output  # a pattern's folder is made
    if refuse_output(PROG, first, scene, args.scene, new_folder=pattern):  # a mesh file...
        return 2
    width, height = args.size or scene.window.size
    problem = check_output(args.output, frames, fps, (width * (2 if right else 1), height))
    if problem is not None:  # the frames the scene's own size would hold
        print(f"{PROG}: {problem}", file=sys.stderr)
        return 2
    read = inputs(scene, args.scene) + (inputs(right) if right is not None else [])
    return render_scene(scene, args.output, args.size, args.time, frames, fps, right=right,
                        inputs=read)  # checked again as each file is written


def _load_stdin(overrides: list[str]) -> object | None:
    """The scene on standard input (`render -`, as `check -`), its problems said as a file's."""
    from eggscene.commands.common import print_warnings
    from eggscene.config.loader import load_scene_bytes, read_stream_bytes
    from eggscene.errors import SceneError

    try:
        scene = load_scene_bytes(read_stream_bytes(sys.stdin.buffer, "<stdin>"), "<stdin>",
                                 overrides=overrides)  # fmt: skip
    except SceneError as error:
        print(error, file=sys.stderr)
        return None
    print_warnings(scene)
    return scene


def _make_folder(output: str) -> bool:
    """Make the folder `output` goes in (`-o new/dir/x.png`); False after saying, in one line,
    why it cannot be made."""
    folder = os.path.dirname(output)
    if not folder or os.path.isdir(folder):
        return True
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as error:
        print(f"{PROG}: cannot make the folder {shown(folder)} for {shown(output)}: "
              f"{error.strerror or error}", file=sys.stderr)  # fmt: skip
        return False
    return True


def run_batch(args: argparse.Namespace, frames: int | None) -> int:
    # Imported here: a still need not load multiprocessing and the process pool.
    from eggscene.commands import batch

    if "-" in args.scenes:
        args.usage_error("argument scene: standard input (-) is one scene; render it alone")
    if (not os.path.isdir(args.output) and not args.output.endswith(("/", os.sep))
            and os.path.splitext(args.output)[1]):  # fmt: skip
        args.usage_error(f"argument -o/--output: {len(args.scenes)} scenes are written into a "
                         f"folder, not one file {shown(args.output)}: give -o DIR/")
    outputs = [batch.output_path(args.output, scene, frames) for scene in args.scenes]
    problem = check_output(outputs[0], frames, args.fps, args.size)
    if problem is not None:
        args.usage_error(f"argument -o/--output: {problem}")
    clashes = sorted({shown(o) for o in outputs if outputs.count(o) > 1})
    if clashes:
        args.usage_error(f"argument -o/--output: two scenes would write {', '.join(clashes)}")
    if os.path.exists(args.output) and not os.path.isdir(args.output):
        args.usage_error(f"argument -o/--output: {shown(args.output)} is not a directory")
    for output in outputs:  # a scene file (of this batch) as an output: before any work
        try:
            files.check_output(output, args.scenes, new_folder=True)
        except files.Unwritable as error:
            print(f"{PROG}: {error.message}", file=sys.stderr)
            return 2
    os.makedirs(args.output, exist_ok=True)
    pairs = zip(args.scenes, outputs, strict=True)
    jobs = [batch.Job(scene, output, tuple(args.overrides), args.size, args.time, frames,
                      args.fps, tuple(outputs)) for scene, output in pairs]  # fmt: skip
    return batch.run_batch(jobs, args.jobs)
