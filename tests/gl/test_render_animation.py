"""`eggscene render --frames N --fps F`: frame k at `--time + k / F`, written as GIF, APNG,
WebP, video (ffmpeg, faked here) or one image per frame; an APNG's frames are exactly the
pictures `render --time` gives; Ctrl+C leaves no half-written file."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence

import eggscene
from eggscene import cli
from eggscene.commands import animation
from eggscene.config.loader import load_scene
from eggscene.gl import headless

SCENE = str(Path(__file__).parents[2] / "scenes" / "two_lights.yaml")
SPEED = "lights.blue.orbit.speed={azimuth: 40, elevation: 25}"  # it moves in every frame
ARGS = ["--set", SPEED, "--size", "40x32", "--frames", "4", "--fps", "2", "--time", "0.25"]
TIMES = [0.25, 0.75, 1.25, 1.75]


def _expected() -> list[np.ndarray]:
    scene = load_scene(SCENE, overrides=[SPEED])
    return [headless.render(scene, size=(40, 32), time=t) for t in TIMES]


def _frames(path: Path) -> list[np.ndarray]:
    with Image.open(path) as image:
        return [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(image)]


@pytest.mark.parametrize("name", ["a.apng", "a.png", "a.webp"])
def test_lossless_frames_are_the_renders_at_their_times(tmp_path, capsys, name):
    out = tmp_path / name
    assert cli.main(["render", SCENE, "-o", str(out), *ARGS]) == 0
    got, want = _frames(out), _expected()
    assert len(got) == 4 and not np.array_equal(want[0], want[1])  # it does move
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)
    assert f"{out}: 40x32, 4 frames" in capsys.readouterr().out
    assert os.listdir(tmp_path) == [name]  # no temporary left


def test_a_gif_loops_with_the_frame_rate(tmp_path):
    out = tmp_path / "a.gif"
    assert cli.main(["render", SCENE, "-o", str(out), *ARGS]) == 0
    with Image.open(out) as image:
        assert image.n_frames == 4 and image.size == (40, 32)
        assert image.info["loop"] == 0 and image.info["duration"] == 500


def test_a_pattern_writes_one_image_per_frame(tmp_path):
    pattern = tmp_path / "frames" / "%03d.png"
    assert cli.main(["render", SCENE, "-o", str(pattern), *ARGS]) == 0
    assert sorted(os.listdir(tmp_path / "frames")) == ["000.png", "001.png", "002.png", "003.png"]
    for k, want in enumerate(_expected()):
        assert np.array_equal(np.asarray(Image.open(tmp_path / "frames" / f"{k:03d}.png")), want)


def test_duration_gives_round_seconds_times_fps_frames(tmp_path):
    out = tmp_path / "a.gif"
    assert cli.main(["render", SCENE, "-o", str(out), "--set", SPEED, "--size", "16x16",
                     "--duration", "1.5", "--fps", "4"]) == 0  # fmt: skip
    assert Image.open(out).n_frames == 6


def _fake_ffmpeg(directory: Path) -> None:
    """An `ffmpeg` that copies its raw input to its last argument (the output file)."""
    directory.mkdir()
    script = directory / "ffmpeg"
    script.write_text('#!/bin/sh\nfor last; do :; done\necho "$@" > "$0.args"\ncat > "$last"\n')
    script.chmod(script.stat().st_mode | stat.S_IEXEC)


def test_a_video_goes_through_ffmpeg(tmp_path, monkeypatch):
    _fake_ffmpeg(tmp_path / "bin")
    monkeypatch.setenv("PATH", str(tmp_path / "bin") + os.pathsep + os.environ["PATH"])
    out = tmp_path / "a.mp4"
    assert cli.main(["render", SCENE, "-o", str(out), *ARGS]) == 0
    raw = np.frombuffer(out.read_bytes(), np.uint8).reshape(4, 32, 40, 3)
    for got, want in zip(raw, _expected(), strict=True):
        assert np.array_equal(got, want)
    passed = (tmp_path / "bin" / "ffmpeg.args").read_text()
    assert "-s 40x32 -r 2 -i -" in passed and "libx264" in passed
    assert sorted(os.listdir(tmp_path)) == ["a.mp4", "bin"]


def test_without_ffmpeg_a_video_is_refused_suggesting_a_gif(tmp_path, monkeypatch, capsys):
    (tmp_path / "empty").mkdir()
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, "-o", str(tmp_path / "a.webm"), *ARGS])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "needs ffmpeg on PATH" in err and ".gif" in err
    assert os.listdir(tmp_path) == ["empty"]


@pytest.mark.parametrize("name", ["a.gif", "a.apng", "a.mp4", "f/%02d.png"])
def test_ctrl_c_leaves_no_half_written_file(tmp_path, monkeypatch, name):
    _fake_ffmpeg(tmp_path / "bin")
    monkeypatch.setenv("PATH", str(tmp_path / "bin") + os.pathsep + os.environ["PATH"])
    real, calls = headless.render, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(headless, "render", interrupted)
    out = tmp_path / name
    assert cli.main(["render", SCENE, "-o", str(out), *ARGS]) == 130
    left = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file())
    left = [p for p in left if not p.startswith("bin")]
    if name.startswith("f/"):  # the frames finished before Ctrl+C stay, each whole
        assert left == ["f/00.png", "f/01.png"]
        assert all(Image.open(tmp_path / p).size == (40, 32) for p in left)
    else:
        assert left == []


def test_progress_is_a_line_per_n_frames_when_stderr_is_no_terminal(tmp_path, capsys):
    out = tmp_path / "a.gif"
    assert cli.main(["render", SCENE, "-o", str(out), "--size", "16x16", "--frames", "20"]) == 0
    lines = capsys.readouterr().err.splitlines()
    assert lines == [f"eggscene render {out}: {k}/20 frames" for k in (2, 4, 6, 8, 10, 12, 14,
                                                                        16, 18, 20)]  # fmt: skip


@pytest.mark.parametrize(
    ("args", "message"),
    [(["-o", "x.bmp", "--frames", "3"], "cannot write '.bmp' animations"),
     (["-o", "x.gif"], "cannot write '.gif' images"),
     (["-o", "x.gif", "--frames", "0"], "expected a whole number >= 1"),
     (["-o", "x.gif", "--frames", "2", "--duration", "1"], "not allowed with"),
     (["-o", "x.gif", "--frames", "2", "--fps", "0"], "expected a number > 0")],
)  # fmt: skip
def test_bad_animation_arguments_are_usage_errors(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, *args])
    assert exit_.value.code == 2 and message in capsys.readouterr().err
    assert os.listdir(tmp_path) == []


def test_the_api_draws_the_frames_render_draws():
    scene = load_scene(SCENE, overrides=[SPEED])
    frames = list(eggscene.render_frames(scene, TIMES, (40, 32)))
    assert all(np.array_equal(g, w) for g, w in zip(frames, _expected(), strict=True))


def test_progress_draws_a_bar_on_a_terminal():
    class Terminal:
        text = ""

        def isatty(self):
            return True

        def write(self, s):
            self.text += s

        def flush(self):
            pass

    stream = Terminal()
    meter = animation.Progress(4, "x", stream)
    for _ in meter.counted(range(4)):
        pass
    assert stream.text.endswith(f"\rx [{'#' * 30}] 4/4 frames\n")
    assert stream.text.count("\r") == 4


def test_turn_makes_a_loop_of_exactly_one_full_turn(gl_context, tmp_path):
    """--turn --frames 12 on a spin of 30 deg/s: 12 frames 1 s apart; the frame that would
    follow the last (t = 12 s, the turn) is the first one again, so the GIF does not jump."""
    from eggscene import cli

    scene = str(Path(__file__).resolve().parents[2] / "scenes" / "egg_yellow.yaml")
    pattern = str(tmp_path / "f%02d.png")
    assert cli.main(["render", scene, "--turn", "--frames", "12", "--size", "48x48",
                     "-o", pattern]) == 0  # fmt: skip
    frames = sorted(tmp_path.glob("f*.png"))
    assert len(frames) == 12
    after = tmp_path / "after.png"
    second = tmp_path / "second.png"
    assert cli.main(["render", scene, "--time", "12", "--size", "48x48", "-o", str(after)]) == 0
    assert cli.main(["render", scene, "--time", "1", "--size", "48x48", "-o", str(second)]) == 0

    def pixels(path):
        return np.asarray(Image.open(path).convert("RGB")).astype(int)

    assert np.abs(pixels(after) - pixels(frames[0])).max() <= 1
    assert np.array_equal(pixels(second), pixels(frames[1]))  # frames are 1 s apart
    assert np.abs(pixels(frames[11]) - pixels(frames[0])).max() > 10  # it does turn


def test_turn_without_anything_moving_says_so(tmp_path, capsys):
    from eggscene import cli

    scene = str(Path(__file__).resolve().parents[2] / "scenes" / "teapot.yaml")
    assert cli.main(["render", scene, "--turn", "-o", str(tmp_path / "t.gif")]) == 2
    assert "nothing in" in capsys.readouterr().err
