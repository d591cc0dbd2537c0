"""Soak (issue 16): thousands of loads and renders in one process, alternating scenes and
sizes, with flat memory. CI runs a short soak; EGGSCENE_SOAK=1 runs ten times longer."""

from __future__ import annotations

import gc
import os
from pathlib import Path

import pytest

from eggscene.config.loader import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENES = [ROOT / "scenes" / name for name in ("two_lights.yaml", "teapot.yaml")]
ROUNDS = 20_000 if os.environ.get("EGGSCENE_SOAK") else 2000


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
            if i % 10 == 0:  # a render costs about 20 loads
                headless.render(scene, size=sizes[(i // 10) % 3], time=i * 0.1)

    rounds(ROUNDS // 5)  # warm: caches, the driver's pools
    gc.collect()
    before = _rss()
    rounds(ROUNDS)
    gc.collect()
    grown = _rss() - before
    print(f"soak: {ROUNDS} loads, {ROUNDS // 10} renders, RSS {before / 1e6:.1f} MB -> "
          f"{(before + grown) / 1e6:.1f} MB ({grown / 1e6:+.1f} MB)")  # fmt: skip
    assert grown < 8_000_000  # 1,500 loads grew 66 MB before
