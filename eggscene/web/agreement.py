"""How closely the page's picture agrees with `eggscene render`'s: the pixels compared and
the figures. Numpy only (the browser that draws the page is the caller's).

The pixels compared are the CPU reference's interior ones (`reference.render_frame`: one
smooth piece of one object around them, where two rasterisers agree on what covers a
pixel), less the two places where the formula itself jumps and two float32 pipelines may
fall on either side: a triangle's edge under flat shading or faceted normals, and a spot's
cone edge; and, given the page's GL_SUBPIXEL_BITS, less the pixels that the rasterisers'
different sub-pixel precision alone moves by more than a level (`snap_sensitive`).
The option cases are shipped scenes with `--set` overrides, one per option of the
`lighting` section and of the objects and lights the program specialises on.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from eggscene.cpu import reference
from eggscene.scene import Scene

FLAT_EDGE_MARGIN = 0.05
"""Pixels from a triangle's edge within which flat shading's colour may be the neighbour's
(the rasterisers snap vertices differently); as tests/gl/test_gpu_vs_reference.py."""

CONE_STEP = math.radians(0.05)
"""A spot's cutoff moved this much either way marks its cone's edge."""

CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    "egg_given_normals": ("egg_given_normals", ()),
    "egg_no_normals": ("egg_no_normals", ()),
    "egg_parametric": ("egg_parametric", ()),
    "egg_yellow": ("egg_yellow", ()),
    "teapot": ("teapot", ()),
    "three_light_types": ("three_light_types", ()),
    "torus": ("torus", ()),
    "two_lights": ("two_lights", ()),
    "gouraud shading": ("two_lights", ("lighting.shading=gouraud",)),
    "flat shading": ("two_lights", ("lighting.shading=flat",)),
    "blinn model": ("two_lights", ("lighting.model=blinn",)),
    "infinite viewer": ("two_lights", ("lighting.viewer=infinite",)),
    "attenuated ambient": ("teapot", ("lighting.attenuate_ambient=true",)),
    "global ambient": ("torus", ("lighting.global_ambient=[0.2, 0.1, 0.3]",)),
    "emission": ("teapot", ("materials.white.emission=[0.15, 0.3, 0]",)),
    "shininess 0": ("torus", ("objects.torus.material.shininess=0",
                              "objects.torus.material.specular=[0.2, 0.2, 0.2]")),
    "fixed-function preset": ("teapot", ("lighting.preset=fixed-function",)),
    "two-sided, inside the egg": ("two_lights", (
        "lighting.two_sided=true", "camera.eye=[0, -1, 2.5]", "camera.target=[0, 0.5, -3]",
        "camera.near=0.1", "camera.fov_y=60", "lights.blue.orbit.radius=2",
        "objects.egg.back_material={ambient: [0.2, 0.05, 0.05], diffuse: [0.9, 0.2, 0.1], "
        "specular: [0.6, 0.6, 0.6], shininess: 12}")),
    "mirrored node": ("two_lights", ("objects.egg.scale=[-1, 1, 1]",)),
    "faceted normals": ("egg_yellow", ("objects.spinner.children.egg.normals=faceted",)),
    "4 samples": ("two_lights", ("window.samples=4",)),
    "srgb output, exposure": ("two_lights", ("output.encoding=srgb", "output.exposure=0.5",
                                             "window.background=[0.1, 0.1, 0.2]")),
}
"""Name: (shipped scene, overrides); the first eight are the shipped scenes as they are."""

SNAP_LEVELS = 1
"""Levels of 255 by which the rasterisers' sub-pixel precision alone may move a compared
pixel: where the reference with the page's vertex grid and the exact one differ by more,
the pixel tests the rasteriser, not the program (`snap_sensitive`)."""


@dataclass(frozen=True)
class Agreement:
    """The page against `render` on the compared pixels (levels of 255, the worst channel).

    Attributes
    ----------
    pixels : how many were compared
    within_1 : the share (0..1) within 1 level
    over_3 : how many differ by more than 3 levels
    worst : the largest difference
    """

    pixels: int
    within_1: float
    over_3: int
    worst: int

    @property
    def met(self) -> bool:
        """The goal: 99 % within 1 level, none over 3."""
        return self.within_1 >= 0.99 and self.over_3 == 0


def compared(scene: Scene, size: tuple[int, int] | None = None, time: float = 0.0,
             subpixel_bits: int | None = None) -> np.ndarray:  # fmt: skip
    """(H, W) bool, top row first: the pixels to compare (see the module's docstring);
    `subpixel_bits`, the page's GL_SUBPIXEL_BITS, drops the `snap_sensitive` ones too."""
    frame = reference.render_frame(scene, size, time)
    mask = frame.interior.copy()
    if subpixel_bits is not None:
        mask &= ~snap_sensitive(scene, size, time, subpixel_bits, frame)
    faceted = any(item.node.shape.normals == "faceted" for item in scene.draw_items(time))
    if scene.lighting.shading == "flat" or faceted:
        mask &= frame.edge_distance > FLAT_EDGE_MARGIN
    if any(light.type == "spot" and light.enabled for light in scene.lights):
        mask &= ~_cone_edges(scene, size, time)
    return mask


def snap_sensitive(scene: Scene, size: tuple[int, int] | None, time: float, subpixel_bits: int,
                   exact: reference.Frame | None = None) -> np.ndarray:  # fmt: skip
    """(H, W) bool: pixels whose 8-bit value moves by more than SNAP_LEVELS when the
    reference's vertices are put on the grid of `subpixel_bits` (a rasteriser's fixed-point
    vertices: SwiftShader's 1/16 pixel against llvmpipe's 1/256). `exact`: the unsnapped
    `render_frame`, when the caller has it.

    Why: moving a vertex by up to half a grid step moves where in its triangle a pixel's
    centre falls, so the page samples the surface up to 1/32 pixel from where `render` does.
    That is a level or two where the picture is smooth, but more where it changes fast across
    a pixel (the highlight on the teapot's thin spout at 160 x 160) or jumps (with shininess
    0 the specular term switches on where N.L crosses 0). With the vertices snapped as
    SwiftShader's, the reference gives the page's picture on every compared pixel of those
    cases (max 0 levels), the exact reference `render`'s (max 0)."""
    if exact is None:
        exact = reference.render_frame(scene, size, time)
    drawn = reference.draw(scene, size, time, subpixel_bits=subpixel_bits)
    snapped = reference.render_frame(scene, time=time, drawn=drawn)

    def levels(color: np.ndarray) -> np.ndarray:
        return np.round(np.clip(color, 0.0, 1.0) * 255).astype(np.int64)

    moved = np.abs(levels(snapped.color) - levels(exact.color)).max(axis=2)
    return moved > SNAP_LEVELS


def _cone_edges(scene: Scene, size: tuple[int, int] | None, time: float) -> np.ndarray:
    def moved(delta: float) -> np.ndarray:
        lights = tuple(
            dataclasses.replace(li, spot=dataclasses.replace(
                li.spot, cutoff=min(li.spot.cutoff + delta, math.pi / 2)))
            if li.type == "spot" and li.spot.cutoff < math.pi else li
            for li in scene.lights
        )  # fmt: skip
        return reference.render(dataclasses.replace(scene, lights=lights), size, time)

    return np.any(moved(CONE_STEP) != moved(-CONE_STEP), axis=2)


def agreement(page: np.ndarray, rendered: np.ndarray, mask: np.ndarray) -> Agreement:
    """The figures of `page` against `rendered`, (H, W, 3) uint8 each, on `mask`."""
    if page.shape != rendered.shape:
        raise ValueError(f"the page is {page.shape}, the render {rendered.shape}")
    difference = np.abs(page.astype(np.int64) - rendered.astype(np.int64)).max(axis=2)[mask]
    if difference.size == 0:
        return Agreement(0, 0.0, 0, 0)
    return Agreement(int(difference.size), float(np.mean(difference <= 1)),
                     int(np.sum(difference > 3)), int(difference.max()))
