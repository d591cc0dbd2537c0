"""Reading a file that a scene names (the scene itself, a mesh): bounded and regular-only;
writing every output: atomically, never over an input, with the umask's or the old file's mode.

Opened without blocking, so that a FIFO (or a device such as /dev/zero, a directory) is
refused at once instead of waiting for a writer, and never read past the limit, so that a
huge or endless file costs no more than the limit.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import BinaryIO


class Unreadable(Exception):
    """Why a file could not be read: `message`, and a `hint` or None."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message, self.hint = message, hint


def _kind(mode: int) -> str | None:
    """What a file that is not a regular one is, in a word or two; None for a regular file."""
    for test, what in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):  # fmt: skip
        if test(mode):
            return what
    return None if stat.S_ISREG(mode) else "not a regular file"


def read_regular(path: str | Path, limit: int, noun: str, over_hint: str) -> bytes:
    """The bytes of the regular file at `path`, at most `limit` of them.

    `noun` names what the file should be in messages ("scene": "is a directory, not a scene
    file"); `over_hint` is the hint for a file over the limit.

    Raises
    ------
    Unreadable
        saying what the file is, or why it could not be read.
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise Unreadable("no such file") from None
    except OSError as error:
        raise Unreadable(f"cannot read: {error.strerror}") from None
    try:
        what = _kind(os.fstat(fd).st_mode)
        if what is not None:
            raise Unreadable(f"is {what}, not a {noun} file",
                             f"a {noun} is a regular file, not over the {limit:,}-byte limit")
        chunks, left = [], limit + 1
        while left > 0:  # a regular file: read() returns what there is, then b""
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as error:
        raise Unreadable(f"cannot read: {error.strerror}") from None
    finally:
        os.close(fd)
    raw = b"".join(chunks)
    if len(raw) > limit:
        raise Unreadable(f"file is over the {limit:,}-byte limit", over_hint)
    return raw


class Unwritable(Exception):
    """Why an output was not written: `message` (the output would replace an input, its
    folder is missing, it is a folder...)."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def same_file(a: str | Path, b: str | Path) -> bool:
    """Whether paths `a` and `b` name one file: the same path once resolved (symlinks and
    `..` followed), or an existing file reached twice (a hard link)."""
    try:
        if os.path.realpath(a) == os.path.realpath(b):
            return True
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def check_output(path: str | Path, inputs: Iterable[str | Path] = (),
                 new_folder: bool = False) -> None:  # fmt: skip
    """Unwritable unless `path` can be an output: not one of `inputs` (the scene, its mesh
    files: what the command read), not a folder, in a folder that exists (unless the command
    makes it: `new_folder`). The one rule every command's output follows, checked before the
    work starts and again when writing."""
    for source in inputs:
        if same_file(path, source):
            raise Unwritable(f"{path} is an input ({source}), which the output would replace; "
                             "write it elsewhere")  # fmt: skip
    if os.path.isdir(path):
        raise Unwritable(f"{path} is a directory")
    folder = os.path.dirname(os.path.abspath(path))
    if not new_folder and not os.path.isdir(folder):
        raise Unwritable(f"the folder {folder} does not exist")


def new_mode(path: str | Path) -> int:
    """The permissions for the file written at `path`: the replaced file's, or for a new file
    what the umask gives (never mkstemp's 0600)."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_atomically(path: str | Path, write: Callable[[BinaryIO], object],
                     inputs: Iterable[str | Path] = ()) -> None:  # fmt: skip
    """Call `write(file)` on a temporary file beside `path`, then rename it to `path`: the old
    file stays whole until the new one is, a failed write (a full disk, an exception in
    `write`) leaves no truncated file behind, only the old one, and the file gets `new_mode`.
    Through a symlink, the link's target is replaced (the link stays a link).

    Raises Unwritable (`check_output`'s rule) or OSError.
    """
    check_output(path, inputs)
    target = os.path.realpath(path)  # a link is written through, not replaced by a file
    directory = os.path.dirname(target)
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=f".{os.path.basename(target)}.",
                                     suffix=".tmp")  # fmt: skip
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temporary, new_mode(target))
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
