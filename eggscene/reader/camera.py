"""Reading the `camera` section (SCENE_FORMAT.md, camera)."""

from __future__ import annotations

import math

from yaml.nodes import Node

from eggscene.config.readers import Validator, fmt
from eggscene.scene import Camera


class CameraReader(Validator):
    """The camera: eye, target, up, field of view, clip planes and the orbit control."""

    def camera(self, node: Node | None) -> Camera:
        d = Camera()
        m = self.section(node, "camera", ("eye", "target", "up", "fov_y", "near", "far", "control"))
        eye = self.vec3(m.get("eye"), "camera.eye", d.eye)
        target = self.vec3(m.get("target"), "camera.target", d.target)
        up = self.vec3(m.get("up"), "camera.up", d.up)
        fov = self.number(
            m.get("fov_y"), "camera.fov_y", 70.0, low=0, high=180, low_open=True, high_open=True
        )
        near = self.number(m.get("near"), "camera.near", d.near, low=0, low_open=True)
        far = self.number(m.get("far"), "camera.far", d.far, low=0, low_open=True)
        if far <= near:
            given = "far" if "far" in m else "near"  # near alone can pass the default far
            self.error(
                m[given],
                f"camera.{given}",
                f"far ({fmt(far)}) must be greater than near ({fmt(near)})",
                None if "far" in m else f"far is {fmt(far)} unless given; give a larger far",
            )
        view = tuple(e - t for e, t in zip(eye, target, strict=True))
        if not all(math.isfinite(c) for c in view):
            # The camera orbits its target at this distance (and projects with it): it must
            # be a float, not only eye and target.
            self.error(
                m.get("eye") or node,
                "camera.eye",
                "eye and target are further apart than a float can hold",
                "keep |eye - target| below about 1.8e308, e.g. move the target nearer",
            )
        elif all(c == 0 for c in view):
            self.error(
                m.get("eye") or node,
                "camera.eye",
                "eye and target are the same point",
                "move the eye away from the point it looks at",
            )
        elif all(c == 0 for c in up):
            self.error(
                m.get("up") or node,
                "camera.up",
                "up is the zero vector, which has no direction",
                "give the direction that is up on the screen, e.g. [0, 1, 0]",
            )
        else:
            # The sine of the angle between them, from unit vectors: |view| may be 1e300 or
            # |up| 1e-300, whose squares overflow or underflow.
            if _norm(_cross(_unit(view), _unit(up))) <= 1e-9:
                self.error(
                    m.get("up") or node,
                    "camera.up",
                    "up is parallel to the view direction (eye - target)",
                    "choose an up vector across the line of sight, e.g. [0, 1, 0]",
                )
        control = None
        if "control" in m:
            control = self.control(m["control"], "camera.control")
        return Camera(
            eye=eye,
            target=target,
            up=up,
            fov_y=math.radians(fov),
            near=near,
            far=far,
            control=control,
        )


def _cross(a: tuple, b: tuple) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a: tuple) -> float:
    return math.hypot(*a)


def _unit(a: tuple) -> tuple:
    """`a` / |a|, scaled by its largest component first so that no step over- or underflows;
    the zero vector stays zero."""
    largest = max(abs(c) for c in a)
    if largest == 0:
        return a
    scaled = tuple(c / largest for c in a)
    return tuple(c / _norm(scaled) for c in scaled)
