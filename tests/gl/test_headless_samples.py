"""Multisampling (`window.samples`, `--samples`): headless, the window's config, the commands.

What 4 samples may change, measured against 0 samples with the CPU reference's masks
(`eggscene.cpu.reference.render_frame`) on a coarse egg:
- a pixel whose samples all lie in one triangle (interior, its centre 0.75 px or more from
  its triangle's edges; the 4-sample pattern lies within 0.375 px of the centre a side) is
  shaded once at its centre either way: byte-identical;
- an interior pixel across an edge between two of the egg's triangles is the mean of both
  triangles' shading at the centre (one of them extrapolated): at most 1 apart;
- the silhouette's pixels blend the egg with the background: much more apart.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene.config.loader import load_scene, load_scene_text
from eggscene.cpu.reference import render_frame
from eggscene.errors import SceneError
from eggscene.gl import headless

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "egg_yellow.yaml"
SIZE = (160, 160)
COARSE = ["objects[0].children[0].resolution=12"]  # large triangles: many pixels inside one


def _samples(scene, n):
    return replace(scene, window=replace(scene.window, samples=n))


@pytest.fixture(scope="module")
def pictures(gl_context):
    scene = load_scene(SCENE, overrides=COARSE)
    plain = headless.render(scene, SIZE).astype(int)
    smooth = headless.render(_samples(scene, 4), SIZE).astype(int)
    return plain, smooth, render_frame(scene, SIZE)


def test_four_samples_change_only_pixels_at_edges(pictures):
    plain, smooth, frame = pictures
    apart = np.abs(plain - smooth).max(axis=2)
    inside = frame.interior & (frame.edge_distance > 0.75)
    seam = frame.interior & ~inside
    assert inside.sum() > 400  # enough pixels for the claim to mean something
    assert np.array_equal(apart[inside], np.zeros(inside.sum()))
    assert apart[seam].max() <= 2  # 1 here (llvmpipe); 2 with resolution 8
    # The silhouette: partial coverage gives values between the egg's and the background's.
    silhouette = ~frame.interior
    assert (apart[silhouette] > 16).sum() > 20
    # Nothing changes far from the egg: the background two pixels off its coverage.
    near = frame.covered.copy()
    for axis in (0, 1):
        for shift in (-2, -1, 1, 2):
            near |= np.roll(frame.covered, shift, axis=axis)
    assert not apart[~near].any()


def test_silhouette_pixels_are_between_the_egg_and_the_background(pictures):
    plain, smooth, frame = pictures
    # Where 0 samples drew background (black) and 4 did not: partly covered, so dimmer than
    # the egg's nearest fully covered pixel would be, yet not black.
    edge = ~frame.covered & (smooth.max(axis=2) > 0)
    assert edge.sum() > 10
    assert not plain[edge].any()


def test_zero_samples_is_the_picture_without_the_key(gl_context):
    scene = load_scene(SCENE, overrides=COARSE)
    explicit = load_scene(SCENE, overrides=[*COARSE, "window.samples=0"])
    assert scene.window.samples == 0
    assert np.array_equal(headless.render(scene, SIZE), headless.render(explicit, SIZE))
    with headless.Offscreen(SIZE) as target:  # the single-sampled target, as before
        target.draw(scene)
        assert np.array_equal(target.read(), headless.render(scene, SIZE))


def test_framebuffers_are_kept_per_sample_count(gl_context):
    scene = load_scene(SCENE, overrides=COARSE)
    headless.render(scene, SIZE)
    headless.render(_samples(scene, 2), SIZE)
    assert {(SIZE, False, 0), (SIZE, False, 2)} <= set(headless._offscreens)


def test_more_samples_than_the_driver_allows_is_said(gl_context):
    limit = headless.max_samples()
    over = [n for n in (2, 4, 8) if n > limit]
    if not over:
        pytest.skip(f"this driver allows {limit} samples: every count of 2, 4, 8 is drawable")
    scene = _samples(load_scene(SCENE, overrides=COARSE), over[0])
    with pytest.raises(ValueError, match=rf"allows at most {limit} \(GL_MAX_SAMPLES\)"):
        headless.render(scene, SIZE)


@pytest.mark.parametrize("samples", [3, 1, 16, -4, True, 4.5])
def test_a_sample_count_outside_the_list_is_a_value_error(samples):
    with pytest.raises(ValueError, match=r"^samples must be one of 0, 2, 4, 8, got "):
        headless.Offscreen(SIZE, samples=samples)


def test_a_bad_samples_value_in_a_file_is_a_located_error():
    text = SCENE.read_text().replace("background: [0, 0, 0]}", "background: [0, 0, 0],\n"
                                     "         samples: 3}", 1)  # fmt: skip
    assert "samples: 3}" in text
    with pytest.raises(SceneError) as caught:
        load_scene_text(text, name="egg.yaml")
    message = str(caught.value)
    assert "window.samples: 3 is not allowed (one of: 0, 2, 4, 8)" in message
    line = text.splitlines().index("         samples: 3}") + 1
    assert f"egg.yaml:{line}:19:" in message


def test_the_window_config_asks_for_the_samples(gl_context):
    # The headless (EGL) display's configs stand in for a screen's: the same request.
    from eggscene.gl import screen

    plain = screen.window_config(0)
    assert plain is not None and plain.samples == 0 and plain.sample_buffers == 0
    smooth = screen.window_config(4)
    if smooth is None or smooth.samples == 0:
        pytest.skip("this EGL display has no multisampled config to ask for")
    assert smooth.sample_buffers == 1 and smooth.samples >= 4


def _eggscene(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "eggscene", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)  # fmt: skip


def test_render_samples_from_the_command_line(gl_context, tmp_path):
    out = tmp_path / "egg.png"
    args = ["render", str(SCENE), "--set", COARSE[0], "--size", "160x160"]
    done = _eggscene(*args, "-o", str(out), "--samples", "4", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    scene = _samples(load_scene(SCENE, overrides=COARSE), 4)
    assert np.array_equal(np.asarray(Image.open(out)), headless.render(scene, SIZE))
    # --samples wins over the file's (and --set's) window.samples.
    done = _eggscene(*args, "--set", "window.samples=2", "--samples", "0", "-o", str(out),
                     cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert np.array_equal(np.asarray(Image.open(out)), headless.render(_samples(scene, 0), SIZE))


@pytest.mark.parametrize("command", ["render", "run"])
def test_samples_outside_the_list_is_a_usage_error(command, tmp_path):
    extra = ["-o", str(tmp_path / "x.png")] if command == "render" else []
    done = _eggscene(command, str(SCENE), *extra, "--samples", "16", cwd=tmp_path)
    assert done.returncode == 2
    assert "argument --samples: expected one of 0, 2, 4, 8, not '16'" in done.stderr
    assert not (tmp_path / "x.png").exists()


def test_closing_a_multisampled_target_deletes_both_framebuffers(gl_context):
    from pyglet import gl

    target = headless.Offscreen(SIZE, samples=2)
    names = [target.fbo, target._ms_fbo]
    buffers = [target._color, target._depth, target._ms_color, target._ms_depth]
    assert all(gl.glIsFramebuffer(n) for n in names)
    assert all(gl.glIsRenderbuffer(n) for n in buffers)
    target.close()
    assert not any(gl.glIsFramebuffer(n) for n in names)
    assert not any(gl.glIsRenderbuffer(n) for n in buffers)
