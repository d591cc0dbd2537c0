"""Soak (issue 16): thousands of loads and renders in one process, alternating scenes and
sizes, with flat memory and as many live GL objects at the end as after the warm-up. CI runs a
short soak; EGGSCENE_SOAK=1 runs ten times longer.

The GL objects are counted by asking the driver (glIsBuffer, glIsVertexArray...) about every
name up to a bound, not by the renderer's own bookkeeping, which is what a leak would get
wrong. A name counts once it has been bound (glGen alone makes no object), as every object
the renderer uses is."""

from __future__ import annotations

import ctypes
import gc
import os
from pathlib import Path

import pytest

from eggscene.config.loader import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = [ROOT / "scenes" / name for name in ("two_lights.yaml", "teapot.yaml")]
ROUNDS = 20_000 if os.environ.get("EGGSCENE_SOAK") else 2000


NAMES = 4096
"""The names asked about, at least: drivers hand out the lowest free name (Mesa), so live
objects sit in a dense range from 1; twice a freshly generated name covers a driver that
counts up instead."""


def _gl_objects() -> dict[str, int]:
    """Live GL objects of each kind in the current context, by asking the driver of each
    name in 1..max(NAMES, 2 * a fresh name)."""
    from pyglet import gl

    fresh = gl.GLuint()
    gl.glGenBuffers(1, ctypes.byref(fresh))  # each kind has its own names; the driver
    gl.glDeleteBuffers(1, ctypes.byref(fresh))  # hands them all out the same way
    limit = max(NAMES, 2 * fresh.value)
    kinds = {
        "buffers": gl.glIsBuffer,
        "vertex arrays": gl.glIsVertexArray,
        "programs": gl.glIsProgram,
        "shaders": gl.glIsShader,
        "framebuffers": gl.glIsFramebuffer,
        "renderbuffers": gl.glIsRenderbuffer,
        "textures": gl.glIsTexture,
    }
    return {kind: sum(bool(live(name)) for name in range(1, limit)) for kind, live in kinds.items()}


def _rss() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not Path("/proc/self/statm").exists(), reason="RSS read from /proc (Linux)")
def test_loads_and_renders_keep_memory_flat():
    headless = pytest.importorskip("eggscene.gl.headless")
    try:
        headless.render(load_scene(SCENES[0]), size=(16, 16))
    except headless.HeadlessUnavailable as error:
        pytest.skip(f"no offscreen OpenGL: {error}")
    sizes = [(16, 16), (24, 16), (16, 32)]

    def rounds(n: int) -> None:
        for i in range(n):
            scene = load_scene(SCENES[i % 2], overrides=[f"title=soak {i}"])
            if i % 20 < 2:  # a render costs about 20 loads; i % 2: both scenes drawn
                headless.render(scene, size=sizes[(i // 2) % 3], time=i * 0.1)

    rounds(ROUNDS // 5)  # warm: caches, the driver's pools
    gc.collect()
    objects = _gl_objects()
    before = _rss()
    rounds(ROUNDS)
    gc.collect()
    grown = _rss() - before
    objects_after = _gl_objects()
    print(f"soak: {ROUNDS} loads, {ROUNDS // 10} renders, RSS {before / 1e6:.1f} MB -> "
          f"{(before + grown) / 1e6:.1f} MB ({grown / 1e6:+.1f} MB); GL objects "
          f"{objects} -> {objects_after}")  # fmt: skip
    assert grown < 8_000_000  # 1,500 loads grew 66 MB before
    # The count sees what the renderer and the offscreen framebuffers made (so it can fail).
    for kind in ("buffers", "vertex arrays", "programs", "framebuffers", "renderbuffers"):
        assert objects[kind] > 0, f"no live {kind} counted after the warm-up: {objects}"
    assert objects_after == objects
