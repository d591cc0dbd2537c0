"""Draw one loaded scene headless (EGL) into an image, or an animation of frames: what
`eggscene render` does for a scene, and each job of a batch in its worker process
(`eggscene.commands.batch`)."""

from __future__ import annotations

import importlib

from eggscene.commands import animation
from eggscene.commands.common import guarded_gl, save_image, shown

PROG = "eggscene render"


def render_scene(
    scene: object,
    output: str,
    size: tuple[int, int] | None,
    start: float,
    frames: int | None,
    fps: float,
    progress: bool = True,
) -> int:
    """Draw `scene` into `output`: a still at `start`, or `frames` frames at `fps`; the exit
    status (GL failures and write failures said on stderr)."""
    # Imported here: loading pyglet is only worth it once the scene is known to be good.
    headless = importlib.import_module("eggscene.gl.headless")  # the one in sys.modules

    if frames is None:
        status, image = guarded_gl(PROG, lambda: headless.render(scene, size=size, time=start))
        return status if image is None else save_image(image, output, PROG)
    times = animation.frame_times(start, frames, fps)
    meter = animation.Progress(frames, f"{PROG} {shown(output)}") if progress else None

    def write() -> tuple[int, int]:
        drawn = headless.render_frames(scene, times, size=size)
        return animation.write_animation(drawn, frames, output, fps, meter)

    status, written = guarded_gl(PROG, lambda: animation.render_status(write, output, frames, PROG))
    return status if written is None else written
