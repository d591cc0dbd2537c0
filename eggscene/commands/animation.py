"""Writing a sequence of frames: an animated GIF, APNG or WebP (Pillow), a video through
`ffmpeg`, or one image per frame by a pattern such as `frames/%04d.png`; with progress on
stderr. Every file is written to a temporary name and renamed when whole, so that Ctrl+C
leaves no half-written file."""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, TextIO

from eggscene.commands.common import IMAGE_FORMATS, image_format, shown
from eggscene.files import Unwritable, new_mode, write_atomically
from eggscene.files import check_output as check_writable

if TYPE_CHECKING:
    import numpy as np

# Extension -> Pillow format and save options for an animation (all loop forever).
PILLOW_ANIMATIONS: dict[str, tuple[str, dict[str, object]]] = {
    ".gif": ("GIF", {"loop": 0}),  # a palette per frame (Pillow's adaptive quantisation)
    ".apng": ("PNG", {"loop": 0}),  # lossless
    ".png": ("PNG", {"loop": 0}),  # an APNG when there is more than one frame
    ".webp": ("WEBP", {"loop": 0, "lossless": True}),
}
# Extension -> ffmpeg's output options (yuv420p: what players expect; it needs even sides).
VIDEOS: dict[str, tuple[str, ...]] = {
    ".mp4": ("-f", "mp4", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18"),
    ".webm": ("-f", "webm", "-c:v", "libvpx-vp9", "-pix_fmt", "yuv420p", "-b:v", "0",
              "-crf", "30"),
}  # fmt: skip
EVEN_SIDES = "pad=ceil(iw/2)*2:ceil(ih/2)*2"
ANIMATION_EXTENSIONS = (*PILLOW_ANIMATIONS, *VIDEOS)


# Frames of one animation: a day at 24 fps for the formats that stream (video, a pattern);
# those Pillow writes hold every frame, so they are bounded by HELD_BYTES of frames too.
MAX_FRAMES = 2_073_600
HELD_BYTES = 1_000_000_000
# Frames per second every format can time: Pillow's GIF, APNG and WebP store a frame's
# duration in milliseconds (GIF: centiseconds) in 16 bits, at most 65,535 ms; above 1000 fps
# a frame lasts under a millisecond, which none of them can say.
FPS_RANGE = (1000 / 65535, 1000.0)
MAX_PATTERN_WIDTH = 64  # `%0Nd`: a file name's digits, not a billion-character name


class AnimationError(ValueError):
    """An output that cannot be written (no ffmpeg, an unknown extension)."""


def frame_times(start: float, frames: int, fps: float) -> Iterator[float]:
    """Frame k at `start + k / fps` seconds, k = 0 .. frames - 1, made as they are drawn."""
    return (start + k / fps for k in range(frames))


_DIRECTIVE = re.compile(r"%[-+ #0]*(\d*)(?:\.(\d*))?([a-zA-Z%]?)")


def is_pattern(path: str) -> bool:
    """Whether `path` names one file per frame (`frames/%04d.png`); its widths are looked at
    before it is formatted (`%999999999d` would make a gigabyte string)."""
    name = os.path.basename(path)
    if "%" not in name:
        return False
    for width, precision, _ in _DIRECTIVE.findall(path):
        if int(width or 0) > MAX_PATTERN_WIDTH or int(precision or 0) > MAX_PATTERN_WIDTH:
            return True  # a pattern, and check_output says what is wrong with it
    try:
        return path % 0 != path % 1
    except (TypeError, ValueError, OverflowError):
        return False


def check_frames(path: str, frames: int, fps: float, size: tuple[int, int] | None) -> None:
    """AnimationError unless `frames` at `fps` can be written to `path` (as `check_output`
    accepts it): within MAX_FRAMES, FPS_RANGE, and for the formats that hold every frame
    (not video or a pattern), within HELD_BYTES at `size` (None: not known yet)."""
    low, high = FPS_RANGE
    if not low <= fps <= high:
        raise AnimationError(f"--fps {fps:g} is out of range: animations are timed in "
                             f"milliseconds, {low:.4g} to {high:g} frames per second")
    if frames > MAX_FRAMES:
        raise AnimationError(f"{frames:,} frames is over the limit of {MAX_FRAMES:,}")
    streams = is_pattern(path) or os.path.splitext(path)[1].lower() in VIDEOS
    if not streams and size is not None:
        width, height = size
        held = frames * width * height * 3
        if held > HELD_BYTES:
            raise AnimationError(f"{frames:,} frames of {width}x{height} would hold "
                                 f"{held / 1e9:,.1f} GB (the format keeps every frame until "
                                 f"the end), over {HELD_BYTES / 1e9:g} GB",
                                 )  # fmt: skip


def check_output(path: str) -> None:
    """AnimationError unless `path` is an animation we can write here: its extension is one
    of ANIMATION_EXTENSIONS (a video needs ffmpeg on PATH), or it is a frame pattern whose
    extension is an image format, whose widths are at most MAX_PATTERN_WIDTH and which
    makes names of no null byte."""
    suffix = os.path.splitext(path)[1].lower()
    if "\0" in path:
        raise AnimationError(f"the output {path!r} has a null byte, which no file name can")
    if is_pattern(path):
        if any(int(w or 0) > MAX_PATTERN_WIDTH or int(p or 0) > MAX_PATTERN_WIDTH
               for w, p, _ in _DIRECTIVE.findall(path)):  # fmt: skip
            raise AnimationError(f"the frame pattern {shown(path)} is wider than "
                                 f"{MAX_PATTERN_WIDTH} characters a number")
        try:
            image_format(path)
        except ValueError as error:
            raise AnimationError(f"the frame pattern {shown(path)}: {error}") from None
        return
    if suffix in VIDEOS:
        if shutil.which("ffmpeg") is None:
            raise AnimationError(f"writing {suffix} video needs ffmpeg on PATH, and there is "
                                 "none; install ffmpeg, or write a .gif (-o out.gif)")  # fmt: skip
        return
    if suffix not in PILLOW_ANIMATIONS:
        images = ", ".join(IMAGE_FORMATS)
        raise AnimationError(
            f"cannot write {suffix!r} animations; the extension must be "
            f"one of {', '.join(ANIMATION_EXTENSIONS)}, or a pattern such as frames/%04d.png "
            f"with one of {images}"
        )


class Progress:
    """Frames done so far, on `stream` (stderr): a bar redrawn in place on a terminal, else a
    line every `every` frames (and at the end)."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None,
                 every: int | None = None) -> None:  # fmt: skip
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        self.bar = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every = every or max(1, total // 10)
        self.done = 0

    def step(self) -> None:
        self.done += 1
        if self.bar:
            filled = 30 * self.done // self.total
            end = "\n" if self.done == self.total else ""
            bar = f"[{'#' * filled}{'.' * (30 - filled)}]"
            text = f"\r{self.label} {bar} {self.done}/{self.total} frames"
            print(text, end=end, file=self.stream, flush=True)
        elif self.done % self.every == 0 or self.done == self.total:
            print(f"{self.label}: {self.done}/{self.total} frames", file=self.stream, flush=True)

    def counted(self, frames: Iterable[np.ndarray]) -> Iterator[np.ndarray]:
        for frame in frames:
            yield frame
            self.step()


def write_animation(frames: Iterable[np.ndarray], count: int, path: str, fps: float,
                    progress: Progress | None = None,
                    inputs: Sequence[str] = ()) -> tuple[int, int]:  # fmt: skip
    """Write `count` frames ((H, W, 3) uint8 each, drawn as they are consumed) to `path` at
    `fps` frames per second, in the format `check_output` accepts; (width, height). No file
    written is one of `inputs` (the files the command read: `files.check_output`)."""
    if progress is not None:
        frames = progress.counted(frames)
    if is_pattern(path):
        return _write_pattern(frames, path, inputs)
    suffix = os.path.splitext(path)[1].lower()
    if suffix in VIDEOS:
        check_writable(path, inputs)  # ffmpeg writes it (through a temporary, renamed)
        return _write_video(frames, path, fps, VIDEOS[suffix])
    from PIL import Image

    # Pillow's writers go over the frames more than once: they are held as images.
    images = [Image.fromarray(frame) for frame in frames]
    format_, options = PILLOW_ANIMATIONS[suffix]
    if len(images) > 1:
        options = {**options, "save_all": True, "append_images": images[1:],
                   "duration": 1000.0 / fps}  # fmt: skip
    if format_ == "PNG" and len(images) > 1:
        options["default_image"] = False  # every frame is a frame (and the still one)
    write_atomically(path, lambda f: images[0].save(f, format=format_, **options), inputs)
    return images[0].size


def _write_pattern(frames: Iterable[np.ndarray], pattern: str,
                   inputs: Sequence[str] = ()) -> tuple[int, int]:  # fmt: skip
    from PIL import Image

    format_, options = IMAGE_FORMATS[os.path.splitext(pattern)[1].lower()]
    size = (0, 0)
    for k, frame in enumerate(frames):
        path = pattern % k
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        image = Image.fromarray(frame)
        write_atomically(path, lambda f, im=image: im.save(f, format=format_, **options),
                         inputs)  # fmt: skip
        size = image.size
    return size


def _write_video(frames: Iterable[np.ndarray], path: str, fps: float,
                 options: tuple[str, ...]) -> tuple[int, int]:  # fmt: skip
    """Pipe the raw RGB frames to ffmpeg, which writes a temporary file renamed when whole."""
    iterator = iter(frames)
    first = next(iterator)
    height, width = first.shape[:2]
    directory = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=f".{os.path.basename(path)}.",
                                     suffix=".tmp")  # fmt: skip
    os.close(fd)
    command = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-", "-vf", EVEN_SIDES,
               *options, temporary]  # fmt: skip
    process = subprocess.Popen(command, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    # Read all the while: a verbose ffmpeg fills the pipe and would block, and its last
    # words ("Unknown encoder") are what to show, not our "Broken pipe".
    said = _Drained(process.stderr)
    try:
        assert process.stdin is not None
        try:
            for frame in _chain(first, iterator):
                process.stdin.write(frame.tobytes())
            process.stdin.close()
        except BrokenPipeError:  # ffmpeg stopped reading: it says why below
            pass
        process.wait()
        said.join()
        if process.returncode != 0:
            raise OSError(f"ffmpeg failed (status {process.returncode}): "
                          f"{said.text() or 'no message'}")  # fmt: skip
        os.chmod(temporary, new_mode(path))
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            process.kill()
        process.wait()
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    return width, height


class _Drained(threading.Thread):
    """A pipe read to its end in a thread, its last KEEP bytes kept."""

    KEEP = 4000

    def __init__(self, pipe: object) -> None:
        super().__init__(daemon=True)
        self.pipe, self.tail = pipe, b""
        self.start()

    def run(self) -> None:
        for chunk in iter(lambda: self.pipe.read1(4096), b""):
            self.tail = (self.tail + chunk)[-self.KEEP :]

    def text(self) -> str:
        return self.tail.decode(errors="replace").strip()[-500:]


def _chain(first: np.ndarray, rest: Iterator[np.ndarray]) -> Iterator[np.ndarray]:
    yield first
    yield from rest


def render_status(write: Callable[[], tuple[int, int]], path: str, frames: int, prog: str) -> int:
    """Run `write`; say what was written on stdout (0), or why not on stderr (1)."""
    try:
        width, height = write()
    except (OSError, KeyError, Unwritable) as error:  # KeyError: a Pillow without the format
        print(f"{prog}: cannot write {shown(path)}: {error}", file=sys.stderr)
        return 1
    print(f"{shown(path)}: {width}x{height}, {frames} frames")
    return 0
