"""The camera: where it looks from and how it projects (the `camera` section)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from eggscene.options import WINDOW_SIZES, Vec3
from eggscene.scene.control import CONTROL, Control
from eggscene.scene.fields import VEC3, Checks, Field, Number, Section, Table

if TYPE_CHECKING:
    import numpy as np


# The narrowest field of view, degrees: a pixel of the largest image (WINDOW_SIZES' 8192)
# must span more than float32's resolution of the eye-space coordinates the GPU projects
# (2**-23 of their size, both ends): below it the picture breaks up (at 1e-8 degrees half of
# it is black) while the float64 reference still draws it whole.
MIN_FOV_Y = round(math.degrees(2 * 2**-23 * WINDOW_SIZES[1]), 3)


@dataclass(frozen=True)
class Camera:
    eye: Vec3 = (0.0, 0.0, 20.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = math.radians(70.0)
    near: float = 1.0
    far: float = 100.0
    control: Control | None = None

    def view_matrix(self) -> np.ndarray:
        """World -> eye space."""
        from eggscene.geometry import transform

        return transform.look_at(self.eye, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Eye -> clip space for a viewport of width / height = `aspect`."""
        from eggscene.geometry import transform

        return transform.perspective(self.fov_y, aspect, self.near, self.far)


def _check(c: Checks) -> None:
    """`far` must be greater than `near`; `eye` and `target` must be different points, and
    `up` neither zero nor along `eye - target`."""
    v = c.values
    near, far = v["near"], v["far"]
    if far <= near:
        given = "far" if c.given("far") else "near"  # near alone can pass the default far
        c.error(given, f"far ({near_far(far)}) must be greater than near ({near_far(near)})",
                None if c.given("far") else f"far is {near_far(far)} unless given; "
                "give a larger far")
    view = tuple(e - t for e, t in zip(v["eye"], v["target"], strict=True))
    if not all(math.isfinite(x) for x in view):
        # The camera orbits its target at this distance (and projects with it): it must be
        # a float, not only eye and target.
        c.error("eye", "eye and target are further apart than a float can hold",
                "keep |eye - target| below about 1.8e308, e.g. move the target nearer")
    elif all(x == 0 for x in view):
        c.error("eye", "eye and target are the same point",
                "move the eye away from the point it looks at")
    elif all(x == 0 for x in v["up"]):
        c.error("up", "up is the zero vector, which has no direction",
                "give the direction that is up on the screen, e.g. [0, 1, 0]")
    elif math.hypot(*_cross(_unit(view), _unit(v["up"]))) <= 1e-9:
        # The sine of the angle between them, from unit vectors: |view| may be 1e300 or
        # |up| 1e-300, whose squares overflow or underflow.
        c.error("up", "up is parallel to the view direction (eye - target)",
                "choose an up vector across the line of sight, e.g. [0, 1, 0]")


def near_far(x: float) -> str:
    return f"{x:g}"


def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a: tuple) -> tuple:
    """`a` / |a|, scaled by its largest component first so that no step over- or underflows;
    the zero vector stays zero."""
    largest = max(abs(x) for x in a)
    if largest == 0:
        return a
    scaled = tuple(x / largest for x in a)
    return tuple(x / math.hypot(*scaled) for x in scaled)


CAMERA = Table(
    "camera",
    Camera,
    (
        Field("eye", VEC3, "where the camera is, world space"),
        Field("target", VEC3, "the point it looks at, world space"),
        Field("up", VEC3, "the direction that is up on the screen; not along eye - target"),
        Field("fov_y", Number(low=MIN_FOV_Y, high=180.0, high_open=True, unit="degrees"),
              f"the vertical field of view; at least {MIN_FOV_Y:g}, where a pixel of the "
              "largest image still spans more than float32 can resolve"),
        Field("near", Number(low=0.0, low_open=True), "the near clipping plane's distance"),
        Field("far", Number(low=0.0, low_open=True), "the far clipping plane's distance, > near"),
        Field("control", Section(lambda: CONTROL),
              "a mouse button that orbits the camera around its target; the wheel zooms"),
    ),
    doc="A perspective camera looking from `eye` at `target`.",
    check=_check,
)
