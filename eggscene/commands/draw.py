"""Draw one loaded scene headless (EGL) into an image, or an animation of frames: what
`eggscene render` does for a scene, and each job of a batch in its worker process
(`eggscene.commands.batch`)."""

from __future__ import annotations

import importlib
from collections.abc import Sequence

from eggscene.commands import animation
from eggscene.commands.common import guarded_gl, save_image, shown
from eggscene.commands.compare import side_by_side

PROG = "eggscene render"


def render_scene(
    scene: object,
    output: str,
    size: tuple[int, int] | None,
    start: float,
    frames: int | None,
    fps: float,
    progress: bool = True,
    right: object | None = None,
    inputs: Sequence[str] = (),
) -> int:
    """Draw `scene` into `output`: a still at `start`, or `frames` frames at `fps`; the exit
    status (GL failures and write failures said on stderr). With `right` (`--compare`) each
    picture is `scene`'s and `right`'s side by side, each exactly its own render. `inputs`:
    the files the command read (`common.inputs`), which the writes refuse to replace."""
    # Imported here: loading pyglet is only worth it once the scene is known to be good.
    headless = importlib.import_module("eggscene.gl.headless")  # the one in sys.modules

    def still(time: float) -> object:
        image = headless.render(scene, size=size, time=time)
        if right is None:
            return image
        return side_by_side(image, headless.render(right, size=size, time=time))

    if frames is None:
        status, image = guarded_gl(PROG, lambda: still(start))
        # tagged sRGB only when every pixel is: a linear side beside an srgb one is not
        srgb = all(s.output.encoding == "srgb" for s in (scene, right) if s is not None)
        return status if image is None else save_image(image, output, PROG, srgb, inputs)
    times = animation.frame_times(start, frames, fps)
    meter = animation.Progress(frames, f"{PROG} {shown(output)}") if progress else None

    def write() -> tuple[int, int]:
        drawn = headless.render_frames(scene, times, size=size) if right is None else (
            still(t) for t in times)
        return animation.write_animation(drawn, frames, output, fps, meter, inputs)

    status, written = guarded_gl(PROG, lambda: animation.render_status(write, output, frames, PROG))
    return status if written is None else written
