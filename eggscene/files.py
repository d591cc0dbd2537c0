"""Reading a file that a scene names (the scene itself, a mesh): bounded and regular-only.

Opened without blocking, so that a FIFO (or a device such as /dev/zero, a directory) is
refused at once instead of waiting for a writer, and never read past the limit, so that a
huge or endless file costs no more than the limit.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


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
