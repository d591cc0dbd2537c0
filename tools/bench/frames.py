"""Headless frames at 800 x 800, drawn and read back: against an empty frame, a lit
pyrender and the practical limit, a minimal moderngl Phong renderer (tools/peers)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from tools.bench.figures import SCENES, Result, measure, sample_runs, timing_of

FRAME_SIZE = (800, 800)
LIGHT_COUNTS = (1, 2, 4, 8)


def our_frame(scene: object, target: object) -> Callable[[], np.ndarray]:
    """One headless frame of `scene`: drawn into `target` and read back (the picture)."""
    from eggscene.gl import headless

    renderer = headless.shared_renderer(scene)

    def frame() -> np.ndarray:
        target.draw(renderer)
        return target.read()

    return frame


def versus_peer(
    peer: str,
    python: str,
    scene: object,
    label: str,
    target: object,
    runs: int,
    rounds: int,
    images: Path | None,
    goal: str,
    within: float,
) -> Result:
    """`scene`'s frame against `peer`'s (tools.peers) at FRAME_SIZE: `rounds` alternating
    rounds of `runs` frames each (ours in this process, the peer's in a child process), all
    samples pooled. The peer counts only when its picture is lit; else the row says
    "invalid" and has no ratio. Goal met when ours <= `within` x the peer's median."""
    from tools import peers

    name = f"{label} 800x800: vs {peer}"
    frame = our_frame(scene, target)
    why = peers.available(peer, python)
    if why is not None:
        return Result("frames", name, timing_of(sample_runs(frame, runs)), extra={"skipped": why})
    mine: list[float] = []
    theirs: list[float] = []
    for _ in range(rounds):
        mine += sample_runs(frame, runs)
        got = peers.run(peer, python, scene, FRAME_SIZE, runs)
        if isinstance(got, str):
            return Result("frames", name, timing_of(mine), extra={"skipped": got})
        theirs += got.samples
    picture = frame()
    ok, peer_mean, our_mean = peers.lit(picture, got.image)
    if images is not None:
        _save_png(picture, images / f"{_slug(label)}-eggscene.png")
        _save_png(got.image, images / f"{_slug(label)}-{peer}.png")
    ours, baseline = timing_of(mine), timing_of(theirs)
    extra = {
        "fps": 1 / ours.median,
        f"{peer}_fps": 1 / baseline.median,
        "peer_mean_over_egg": peer_mean,
        "our_mean_over_egg": our_mean,
        "peer": f"{peer} {got.version}, {got.gl_renderer}",
    }
    description = {
        "pyrender": "pyrender OffscreenRenderer (lit), same triangles, lights, culling",
        "moderngl": "minimal moderngl Phong, same mesh, lights, culling, read-back",
    }[peer]
    if not ok:
        extra["invalid"] = (
            f"{peer}'s picture is unlit: mean {peer_mean:.1f} over the egg's pixels against "
            f"our {our_mean:.1f} (needs {peers.LIT_FRACTION:.0%})"
        )
        return Result("frames", name, ours, description, extra=extra)
    return Result("frames", name, ours, description, baseline, goal,
                  ours.median <= within * baseline.median, extra)  # fmt: skip


def _slug(label: str) -> str:
    return "-".join(label.replace(",", "").split())


def _save_png(image: np.ndarray, path: Path) -> None:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)


def bench_frames(
    quick: bool,
    pyrender_python: str = sys.executable,
    moderngl_python: str = sys.executable,
    images: Path | None = None,
) -> list[Result]:
    """Headless frames at 800 x 800, drawn and read back: two_lights and teapot against an
    empty frame and against pyrender (lit, verified), and two_lights with 1, 2, 4 and 8
    lights against the practical limit, a minimal Phong renderer in moderngl."""
    from pyglet import gl

    from eggscene import load_scene
    from eggscene.config.loader import load_scene_text
    from eggscene.gl import headless
    from tools import peers

    # 180 frames of each side in 6 alternating rounds: the machine's drift over a run (load
    # from elsewhere, clocks) falls on both sides alike
    runs = 10 if quick else 30
    rounds = 1 if quick else 6
    results = []
    target = headless.Offscreen(FRAME_SIZE)

    def empty() -> None:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, target.fbo)
        gl.glClearColor(0, 0, 0, 1)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        target.read()

    empty_timing = measure(empty, runs)
    for name in ("two_lights", "teapot"):
        scene = load_scene(SCENES / f"{name}.yaml")
        ours = measure(our_frame(scene, target), runs, warmup=3)
        # No goal: a constant-colour shader on the same mesh is already 3.5-4x this on
        # llvmpipe; the practical limit is the moderngl rows below.
        results.append(Result("frames", f"{name} 800x800: vs empty frame", ours,
                              "clear + read back an empty frame", empty_timing,
                              extra={"fps": 1 / ours.median}))  # fmt: skip
        results.append(versus_peer("pyrender", pyrender_python, scene, name, target, runs,
                                   rounds, images, ">= 2x pyrender's rate", 0.5))  # fmt: skip
    text = (SCENES / "two_lights.yaml").read_text()
    for count in LIGHT_COUNTS:
        scene = load_scene_text(peers.with_lights(text, count), name=f"two_lights, {count} lights")
        label = f"two_lights, {count} light{'s' if count > 1 else ''}"
        goal = "within 1.05x of the moderngl limit"
        results.append(versus_peer("moderngl", moderngl_python, scene, label, target, runs,
                                   rounds, images, goal, 1.05))  # fmt: skip
    target.close()
    return results
