"""The live state the mouse changes: one orbit controller per orbit light, one for the camera.

`orbit.OrbitController` is the light's controller as the exercise has it (angles wrap, the
elevation goes over the pole). The camera orbits its target the same way, except that its
elevation stops short of the poles: at a pole the view direction is parallel to `up` and
`look_at` has no sideways axis, so the picture would spin. Pure numpy, no GL: the window
only forwards deltas (see `eggscene.app.input`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from eggscene.app.orbit import OrbitController
from eggscene.geometry import transform
from eggscene.geometry.bounds import scene_sphere
from eggscene.geometry.orbit import orbit_position, wrap
from eggscene.scene import Camera, Light, Scene
from eggscene.scene.control import Control

MAX_CAMERA_ELEVATION = math.radians(89.0)  # short of the pole, where look_at degenerates
ZOOM_PER_CLICK = 0.9  # one scroll click towards the target scales the distance by this


def orbit_angles(offset: np.ndarray) -> tuple[float, float, float]:
    """(radius, azimuth, elevation) of `offset`, the inverse of `orbit_position`.

    Azimuth in [0, 2 pi), elevation in [-pi/2, pi/2]; `offset` must not be zero.
    """
    x, y, z = (float(c) for c in offset)
    radius = math.hypot(x, y, z)  # neither over- nor underflows where x * x would
    if radius == 0:
        raise ValueError("a zero offset has no direction")
    return radius, wrap(math.atan2(z, x)), math.asin(max(-1.0, min(1.0, y / radius)))


def up_basis(up: np.ndarray | tuple[float, float, float]) -> np.ndarray:
    """(3, 3) columns (side, up, forward): the frame whose y axis is `up`.

    The orbit formula has its pole on y; for the usual up = +y this is the identity, so the
    camera's azimuth and elevation mean what they mean for lights.
    """
    u = transform.unit(up)  # up may be as short as 1e-300 or as long as 1e300
    side = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 0.0, -1.0])
    side = transform.unit(side - side.dot(u) * u)
    return np.column_stack([side, u, np.cross(side, u)])


class CameraOrbit:
    """The camera on a sphere around its target, dragged and zoomed by the mouse.

    The initial azimuth, elevation and radius come from ``eye - target`` in the frame of
    the camera's `up`, so an untouched camera shows exactly what the file says.
    """

    def __init__(
        self, camera: Camera, sphere: tuple[np.ndarray, float] | None = None, aspect: float = 1.0
    ) -> None:
        self.camera = camera
        self.basis = up_basis(camera.up)
        self.sphere = sphere  # (centre (3,), radius), world space: the zoom stops outside it
        self.aspect = aspect  # the window's width / height, for the near plane's corners
        self.target = np.asarray(camera.target, dtype=np.float64)  # world space; pan moves it
        offset = np.asarray(camera.eye, dtype=np.float64) - self.target
        radius, azimuth, elevation = orbit_angles(self.basis.T @ offset)
        # A camera the file binds no button to still turns, on the window's free button
        # (`input.InputMap`), at a control's default rate.
        control = camera.control or Control(button="middle")
        radians_per_pixel = math.radians(control.degrees_per_pixel)
        self.orbit = OrbitController(radius, azimuth, elevation, radians_per_pixel)

    def drag(self, dx: float, dy: float) -> None:
        """Turn the camera as if grabbing the scene: dx > 0 (right) turns the scene right,
        dy > 0 (up) tilts its front up. The elevation stops short of the poles; a file's
        eye nearer a pole than that stays where it is until dragged back, never jumps."""
        o = self.orbit
        o.azimuth = wrap(o.azimuth + dx * o.radians_per_pixel)
        lo = min(-MAX_CAMERA_ELEVATION, o.elevation)
        hi = max(MAX_CAMERA_ELEVATION, o.elevation)
        o.elevation = min(max(o.elevation - dy * o.radians_per_pixel, lo), hi)

    def pan(self, dx: float, dy: float, height: float) -> None:
        """Move the eye and the target across the view by (dx, dy) pixels (y up) of a view
        `height` pixels high: what is at the target's depth follows the mouse."""
        per_pixel = 2 * self.orbit.radius * math.tan(self.camera.fov_y / 2) / max(height, 1)
        rows = self.view_matrix()[:3, :3]  # world -> eye rotation: rows are right, up, back
        self.target = self.target - per_pixel * (dx * rows[0] + dy * rows[1])

    def closest(self) -> float:
        """The smallest distance from the target the zoom goes to: the near plane, and with a
        `sphere`, the eye kept out of it by the near plane's reach (so that the near plane
        never cuts into the objects and the view does not fill with their inside)."""
        near = self.camera.near
        if self.sphere is None:
            return near
        center, radius = self.sphere
        half = math.tan(self.camera.fov_y / 2)
        reach = near * math.sqrt(1 + half**2 * (1 + max(self.aspect, 1.0) ** 2))
        return max(near, float(np.linalg.norm(self.target - center)) + radius + reach)

    def zoom(self, clicks: float) -> None:
        """Scroll `clicks` (> 0 towards the target), no nearer than `closest()` (a file's eye
        already nearer stays, never jumps out) and no further than the far plane."""
        lo = min(self.closest(), self.orbit.radius)
        self.orbit.zoom(ZOOM_PER_CLICK**clicks, lo=lo, hi=max(self.camera.far, lo))

    def reset(self) -> None:
        """Back to the file's view: eye and target."""
        self.orbit.reset()
        self.target = np.asarray(self.camera.target, dtype=np.float64)

    def eye(self) -> np.ndarray:
        """(3,) float64, world space."""
        o = self.orbit
        local = orbit_position(o.radius, o.azimuth, o.elevation)
        return self.target + self.basis @ local

    def view_matrix(self) -> np.ndarray:
        """(4, 4) world -> eye space."""
        return transform.look_at(self.eye(), self.target, self.camera.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """(4, 4) eye -> clip space; the lens is the file's, only the eye moves."""
        return self.camera.projection_matrix(aspect)

    def angles(self) -> tuple[float, float, float]:
        """(azimuth, elevation, radius), radians and world units."""
        return self.orbit.azimuth, self.orbit.elevation, self.orbit.radius


def light_controller(light: Light) -> OrbitController | None:
    """The orbit controller of an orbit light at the file's angles; None for a fixed light."""
    if light.orbit is None:
        return None
    o = light.orbit
    degrees = light.control.degrees_per_pixel if light.control else 0.0
    speeds = (o.speed.azimuth, o.speed.elevation) if o.speed is not None else (0.0, 0.0)
    return OrbitController(o.radius, o.azimuth, o.elevation, math.radians(degrees), o.center,
                           speeds=speeds)  # fmt: skip


def _carry(old: OrbitController, new: OrbitController, old_file: tuple, new_file: tuple) -> None:
    """Keep `old`'s live values in `new` for each of azimuth, elevation and radius that the
    file did not change: what the user dragged stays, what the user edited applies."""
    live = (old.azimuth, old.elevation, old.radius)
    values = [lv if of == nf else nf for lv, of, nf in zip(live, old_file, new_file, strict=True)]
    new.azimuth, new.elevation, new.radius = values


def _file_values(light: Light) -> tuple[float, float, float]:
    o = light.orbit
    assert o is not None
    return o.azimuth, o.elevation, o.radius


def _camera_place(camera: Camera) -> tuple:
    return camera.eye, camera.target, camera.up


@dataclass
class SceneControls:
    """Every controller of one scene: `lights` by name (orbit lights only) and the camera."""

    scene: Scene
    lights: dict[str, OrbitController]
    camera: CameraOrbit

    @classmethod
    def from_scene(cls, scene: Scene) -> SceneControls:
        lights = {
            light.name: c for light in scene.lights if (c := light_controller(light)) is not None
        }
        width, height = scene.window.size
        sphere = scene_sphere(scene) if scene.objects else None
        return cls(scene, lights, CameraOrbit(scene.camera, sphere, width / max(height, 1)))

    def reloaded(self, scene: Scene) -> SceneControls:
        """The controls of the reloaded `scene`, keeping the current angles of each light that
        still exists (and of the camera) unless the file changed them; `reset` goes to the
        new file's values.

        Per light, each of azimuth, elevation and radius is kept unless its value in the file
        changed, so that editing the radius does not undo a drag.
        """
        new = SceneControls.from_scene(scene)
        before = {light.name: light for light in self.scene.lights}
        for light in scene.lights:
            old = before.get(light.name)
            if old is None or old.orbit is None or light.orbit is None:
                continue
            _carry(self.lights[light.name], new.lights[light.name], _file_values(old),
                   _file_values(light))  # fmt: skip
        # The camera's place is one key (eye): edited, it applies whole; else it stays.
        if _camera_place(self.scene.camera) == _camera_place(scene.camera):
            o = self.camera.orbit
            new.camera.orbit.azimuth, new.camera.orbit.elevation = o.azimuth, o.elevation
            new.camera.orbit.radius = o.radius
            new.camera.target = self.camera.target
        return new

    def reset(self) -> None:
        """Back to the file's angles, radii and camera."""
        for controller in self.lights.values():
            controller.reset()
        self.camera.reset()

    def light_positions(self, time: float = 0.0) -> Mapping[str, np.ndarray]:
        """Light name -> (3,) float64 world position at animation time `time`, for every
        orbit light: its live (dragged) angles plus its `orbit.speed` times `time`."""
        return {name: c.position(time) for name, c in self.lights.items()}


def live_scene(controls: SceneControls) -> Scene:
    """`controls.scene` with each orbit light at its live (dragged) angles and radius and the
    camera at its live eye and target: the scene the window draws, for the CPU reference
    (`eggscene explain` on it gives the window's numbers). A moving light keeps its speed, so
    at time t it is where `light_positions(t)` puts it."""
    scene = controls.scene
    lights = []
    for light in scene.lights:
        c = controls.lights.get(light.name)
        if c is not None and light.orbit is not None:
            orbit = replace(light.orbit, azimuth=c.azimuth, elevation=c.elevation,
                            radius=c.radius)  # fmt: skip
            light = replace(light, orbit=orbit)
        lights.append(light)
    eye = tuple(float(v) for v in controls.camera.eye())
    target = tuple(float(v) for v in controls.camera.target)
    return replace(scene, lights=tuple(lights), camera=replace(scene.camera, eye=eye,
                                                               target=target))  # fmt: skip
