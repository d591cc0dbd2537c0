"""The keys' live changes drawn (`+` / `-`, `X`, `G`, `M`: `live.Live`), as functions of the
window: at once when the renderer has every mesh they need, else once `builds.BuildQueue` has
built them off the UI thread, the last scene drawn meanwhile and the progress in the message
box; and the reload the window left to the queue (`SceneWindow._reloaded`), finished once
its meshes are built.

The window holds `live` (drawn) and `wanted` (asked for by the keys, maybe still building);
the keys' next change starts from `wanted`, so that presses while it builds add up.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import TYPE_CHECKING

from eggscene.app.builds import BuildFailed, Built, Progress, Request, over_budget
from eggscene.app.live import Live, resolutions
from eggscene.scene import Scene, Shape

if TYPE_CHECKING:  # annotations only: the window imports this module
    from eggscene.app.window import SceneWindow
    from eggscene.geometry.mesh import Mesh

PROGRESS_REFRESH = 0.25  # seconds between the progress message's updates: readable, cheap


def set_live(window: SceneWindow, live: Live) -> None:
    """Draw the file's scene with the keys' changes `live` from now on: at once when its
    meshes are uploaded already, else once they are built off the UI thread. A change over
    the load's budget of vertices, or that does not draw (a mesh too big for the GPU, say),
    is refused with a message."""
    if live == window.wanted:
        return
    file_scene = window.reloader.scene
    scene = live.apply(file_scene)
    problem = over_budget(scene)
    if problem is not None:
        window.say(f"not drawn: {problem}")
        return
    window.wanted = live
    carried = window._reload_pending  # a reload waits for its meshes: it goes with them
    missing = tuple(s for s in scene.shapes() if not window.renderer.has_mesh(s)
                    and s not in (carried or {}))  # fmt: skip
    if not missing and carried is None:
        window.builds.cancel()
        show_live(window, live, scene, {})
        return
    request = Request(live, file_scene, scene, missing, carried or {}, carried is not None)
    window.builds.submit(request)
    if missing:
        window.say(Progress(request, 0, 0.0).text())  # then refreshed while it builds
    window._progress_shown = time.perf_counter()


def show_live(window: SceneWindow, live: Live, scene: Scene, built: Mapping[Shape, Mesh]) -> bool:
    """Draw `scene` (`live` on the file's), its new meshes in `built`; False if it does not
    draw, said in the message box."""
    try:
        window.renderer.set_scene(scene, built)
    except Exception as error:
        window.renderer.set_scene(window.scene)
        window.wanted = window.live
        window.say(f"cannot draw that: {type(error).__name__}: {error}")
        return False
    window.live = window.wanted = live
    window._set_controls(window.controls.reloaded(scene))
    return True


def take_build(window: SceneWindow) -> None:
    """Every frame: draw what the keys asked for once its meshes are built; meanwhile show
    the progress in the message box."""
    done = window.builds.poll()
    if done is not None and done.request.reloading:
        _finish_reload(window, done)
    elif isinstance(done, Built):
        request = done.request
        if request.file_scene is not window.reloader.scene:  # the file reloaded meanwhile
            window.wanted = window.live
            set_live(window, request.live)
        elif show_live(window, request.live, request.scene, done.meshes):
            window.say(_drawn_text(request.live, window.reloader.scene))
    elif isinstance(done, BuildFailed):
        window.wanted = window.live
        window.say(f"{done.message}; still drawing the last scene")
    elif window.builds.busy:
        now = time.perf_counter()
        progress = window.builds.progress()
        if progress is not None and now - window._progress_shown >= PROGRESS_REFRESH:
            window._progress_shown = now
            window._show_message(progress.text())


def _finish_reload(window: SceneWindow, done: Built | BuildFailed) -> None:
    """The reload `_reloaded` left to the build queue, its meshes built now; then what the
    keys asked for meanwhile (its request was replaced by this one)."""
    request = done.request
    if request.file_scene is not window.reloader.scene:
        return  # the file changed again: its own reload follows
    window._reload_pending = None
    if isinstance(done, BuildFailed):
        window.wanted = window.live
        window._failed(window.reloader.reject(done.message), "cannot draw")
        return
    window.live = request.live  # the keys' changes it was built for
    # then what the keys asked for meanwhile (`_reloaded` draws it on this scene)
    window._reloaded(request.file_scene, {**request.carried, **done.meshes})


def _drawn_text(live: Live, file_scene: Scene) -> str:
    """What a key's change now drawn is, for the message box: the resolutions after `+` or
    `-`, else that it is drawn."""
    shown = resolutions(live.apply(file_scene))
    return "resolution: " + ", ".join(shown) if shown else "drawn"
