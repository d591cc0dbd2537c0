"""A mouse binding of an orbit controller (a light's or the camera's)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Control:
    """A mouse button bound to an orbit controller (a light's or the camera's)."""

    button: str
    degrees_per_pixel: float = 0.5
