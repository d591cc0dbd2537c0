"""A mouse binding of an orbit controller (a light's or the camera's)."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import Checks, Choice, Field, Number, Table
from eggscene.scene.options import BUTTONS


@dataclass(frozen=True)
class Control:
    """A mouse button bound to an orbit controller (a light's or the camera's)."""

    button: str
    degrees_per_pixel: float = 0.5


def _check(c: Checks) -> None:
    """A button is bound at most once in a scene (by a light or the camera)."""
    if c.given("button"):
        c.claim("button", c.values["button"], "button")


CONTROL = Table(
    "control",
    Control,
    (
        Field("button", Choice(BUTTONS), "the mouse button that drags it", required=True),
        Field(
            "degrees_per_pixel",
            Number(low=-360.0, high=360.0, nonzero=True),
            "degrees of azimuth (horizontal) and elevation (vertical) per pixel dragged",
            hint="e.g. 0.5; a negative value turns the drag around",
        ),
    ),
    doc="While the button is held, horizontal mouse motion changes the azimuth and vertical "
    "motion the elevation, in proportion; angles wrap, and elevation passes over the pole. "
    "A light follows the mouse: the sign of each angle's change is chosen when the button is "
    "pressed, from where the light is seen from the camera, so that dragging right moves it "
    "right on screen and dragging up moves it up, whether it is in front of the object or "
    "behind it (behind, dragging right increases the azimuth; in front, it decreases it). "
    "The choice holds for the whole drag: carried over the sphere's edge (its outline as the "
    "camera sees it), the light goes on round to the other side, and so turns back on "
    "screen while the mouse keeps going; release and press again to follow the mouse anew. "
    "The camera's drag turns the scene as if grabbing it; Shift + its button pans, and its "
    "zoom stops before the near plane enters the sphere around the objects. "
    "One binding per button in a scene.",
    check=_check,
)
