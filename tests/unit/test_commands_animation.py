"""Animations checked before anything is drawn (frame counts, rates, patterns, memory), and
ffmpeg's own words shown when it fails, its stderr drained while the frames are written."""

from __future__ import annotations

import argparse
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from eggscene.commands import animation, render


def _args(**kw: object) -> argparse.Namespace:
    base = {"frames": None, "duration": None, "fps": 24.0}
    return argparse.Namespace(**{**base, **kw})


def test_a_duration_and_fps_near_the_float_limit_is_over_the_frame_limit():
    frames = render.frame_count(_args(duration=1e308, fps=1e308))  # no OverflowError
    assert frames > animation.MAX_FRAMES
    assert "over the limit" in render.check_output("a.gif", frames, 1000.0)


@pytest.mark.parametrize(
    ("path", "frames", "fps", "size", "message"),
    [
        ("a.gif", 100_000_000, 24.0, None, "over the limit of"),
        ("a.gif", 3, 0.001, None, "--fps 0.001 is out of range"),
        ("a.gif", 3, 1e308, None, "out of range"),
        ("f%999999999d.png", 3, 24.0, None, "wider than 64"),
        ("a\0b.gif", 3, 24.0, None, "null byte"),
        ("a.gif", 10_000, 24.0, (800, 800), "GB"),  # Pillow holds every frame
    ],
)
def test_animations_are_refused_before_drawing(path, frames, fps, size, message):
    problem = render.check_output(path, frames, fps, size)
    assert problem is not None and message in problem


def test_a_long_video_or_pattern_streams_and_is_not_bounded_by_memory(tmp_path):
    assert render.check_output(str(tmp_path / "f%04d.png"), 10_000, 24.0, (800, 800)) is None


def test_frame_times_are_made_as_they_are_drawn():
    times = animation.frame_times(0.0, 10**12, 24.0)  # a list would not fit in memory
    assert next(iter(times)) == 0.0


def _fake_ffmpeg(tmp_path: Path, body: str, monkeypatch) -> None:
    script = tmp_path / "bin" / "ffmpeg"
    script.parent.mkdir()
    script.write_text("#!/bin/sh\n" + body)
    script.chmod(script.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("PATH", f"{script.parent}{os.pathsep}{os.environ['PATH']}")


def _frames(n: int) -> list[np.ndarray]:
    return [np.zeros((64, 64, 3), np.uint8)] * n


def test_ffmpegs_own_message_is_shown_not_a_broken_pipe(tmp_path, monkeypatch):
    _fake_ffmpeg(tmp_path, "echo \"Unknown encoder 'libx264'\" >&2\nexit 1\n", monkeypatch)
    out = tmp_path / "a.mp4"
    with pytest.raises(OSError, match="Unknown encoder 'libx264'"):
        animation.write_animation(iter(_frames(200)), 200, str(out), 24.0)
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["bin"]


def test_a_verbose_ffmpeg_does_not_deadlock(tmp_path, monkeypatch):
    # 2 MB on stderr before it reads a byte: an undrained pipe (64 KB) would block it forever
    _fake_ffmpeg(tmp_path, 'head -c 2000000 /dev/zero >&2\ncat > /dev/null\n'
                 'for last; do :; done\necho done > "$last"\n', monkeypatch)  # fmt: skip
    out = tmp_path / "a.mp4"
    size = animation.write_animation(iter(_frames(50)), 50, str(out), 24.0)
    assert size == (64, 64) and out.read_text() == "done\n"
