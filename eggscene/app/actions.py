"""What each key's action does to the window: the dispatch behind `on_key_press`, once the
window has turned pyglet's key and modifiers into an action's name (`input.ACTIONS`,
`CTRL_ACTIONS`, `SHIFT_ACTIONS`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from eggscene.app import hud

if TYPE_CHECKING:  # annotations only: the window imports this module
    from eggscene.app.window import SceneWindow


def act(window: SceneWindow, action: str | None) -> None:
    """Do `action` (None, or an unknown name: nothing) on `window`."""
    file_scene = window.reloader.scene
    if action == "quit":
        if window.picked.kept is not None:
            window.clear_pick()
        else:
            window.close()
    elif action == "pick":
        window.picked.arm()
        window.say("click a point to explain it (Esc clears it)")
    elif action == "orbits":
        window._set_view(orbits=not window.state.orbits)
    elif action == "reset":
        window.controls.reset()
    elif action == "pause":
        window._set_view(paused=not window.state.paused)
    elif action == "home":
        window.controls.camera.reset()
    elif action == "hud":
        window._set_view(hud=hud.next_hud(window.state.hud))
    # From what the keys asked for last (`wanted`), which may still be building: presses
    # while it builds add up, and the newest is what gets built (`builds.BuildQueue`).
    elif action == "shading":
        window._set_live(window.wanted.next_shading(file_scene))
    elif action == "model":
        window._set_live(window.wanted.other_model(file_scene))
    elif action in ("finer", "coarser"):
        window._set_live(window.wanted.resolution(file_scene, 2 if action == "finer" else -2))
    elif action == "save":
        window._save_file()
    elif action == "markers":
        window._set_view(markers=not window.state.markers)
    elif action == "normals":
        window._set_view(normals=not window.state.normals)
    elif action == "no_normals":
        window._set_live(window.wanted.other_normals())
        window.say("lit with normals: none (Fig. 3)" if window.wanted.no_normals
                 else "lit with the scene's normals")  # fmt: skip
    elif action in ("line", "point", "fill"):
        window._set_view(polygon_mode=action)
    elif action == "screenshot":
        window._screenshot = "bare"  # the picture alone, as `eggscene render` draws it
    elif action == "screenshot_hud":
        window._screenshot = "hud"  # what the window shows
