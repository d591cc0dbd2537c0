"""Newell's teapot as freeglut 3 stores it: 10 bicubic Bezier patches over 129 control points.

These are the numbers of freeglut 3's `src/fg_teapot_data.h` (`patchdata_teapot`,
`cpdata_teapot`), which derive from Martin Newell's 1975 teapot (via Jim Blinn, Philip
Schneider and Juhana Kouhia's `teasetorig` archive). freeglut removed duplicate control points,
kept one quadrant of the rotationally symmetric parts and one half of the handle and spout, and
added a bottom. The data are facts; the code that uses them is `eggscene.geometry.teapot`.

Coordinates are Newell's original ones: z is up, the body is centred on the z axis, the base
at z = 0 and the lid's knob at z = 3.15, the spout towards +x and the handle towards -x.
`eggscene.geometry.teapot` turns them into glutSolidTeapot's frame.
"""

from __future__ import annotations

import numpy as np

CONTROL_POINTS = np.array(
    [
        # rim (0-15)
        (1.4, 0.0, 2.4), (1.4, -0.784, 2.4), (0.784, -1.4, 2.4), (0.0, -1.4, 2.4),
        (1.3375, 0.0, 2.53125), (1.3375, -0.749, 2.53125),
        (0.749, -1.3375, 2.53125), (0.0, -1.3375, 2.53125),
        (1.4375, 0.0, 2.53125), (1.4375, -0.805, 2.53125),
        (0.805, -1.4375, 2.53125), (0.0, -1.4375, 2.53125),
        (1.5, 0.0, 2.4), (1.5, -0.84, 2.4), (0.84, -1.5, 2.4), (0.0, -1.5, 2.4),
        # body (16-39)
        (1.75, 0.0, 1.875), (1.75, -0.98, 1.875), (0.98, -1.75, 1.875), (0.0, -1.75, 1.875),
        (2.0, 0.0, 1.35), (2.0, -1.12, 1.35), (1.12, -2.0, 1.35), (0.0, -2.0, 1.35),
        (2.0, 0.0, 0.9), (2.0, -1.12, 0.9), (1.12, -2.0, 0.9), (0.0, -2.0, 0.9),
        (2.0, 0.0, 0.45), (2.0, -1.12, 0.45), (1.12, -2.0, 0.45), (0.0, -2.0, 0.45),
        (1.5, 0.0, 0.225), (1.5, -0.84, 0.225), (0.84, -1.5, 0.225), (0.0, -1.5, 0.225),
        (1.5, 0.0, 0.15), (1.5, -0.84, 0.15), (0.84, -1.5, 0.15), (0.0, -1.5, 0.15),
        # lid (40-63); 41 and 42 sit 0.002 off the knob's apex 40
        (0.0, 0.0, 3.15), (0.0, -0.002, 3.15), (0.002, 0.0, 3.15),
        (0.8, 0.0, 3.15), (0.8, -0.45, 3.15), (0.45, -0.8, 3.15), (0.0, -0.8, 3.15),
        (0.0, 0.0, 2.85),
        (0.2, 0.0, 2.7), (0.2, -0.112, 2.7), (0.112, -0.2, 2.7), (0.0, -0.2, 2.7),
        (0.4, 0.0, 2.55), (0.4, -0.224, 2.55), (0.224, -0.4, 2.55), (0.0, -0.4, 2.55),
        (1.3, 0.0, 2.55), (1.3, -0.728, 2.55), (0.728, -1.3, 2.55), (0.0, -1.3, 2.55),
        (1.3, 0.0, 2.4), (1.3, -0.728, 2.4), (0.728, -1.3, 2.4), (0.0, -1.3, 2.4),
        # bottom (64-72), freeglut's addition; 64 is the centre of the base
        (0.0, 0.0, 0.0),
        (0.0, -1.425, 0.0), (0.798, -1.425, 0.0), (1.425, -0.798, 0.0), (1.425, 0.0, 0.0),
        (0.0, -1.5, 0.075), (0.84, -1.5, 0.075), (1.5, -0.84, 0.075), (1.5, 0.0, 0.075),
        # handle (73-100)
        (-1.6, 0.0, 2.025), (-1.6, -0.3, 2.025), (-1.5, -0.3, 2.25), (-1.5, 0.0, 2.25),
        (-2.3, 0.0, 2.025), (-2.3, -0.3, 2.025), (-2.5, -0.3, 2.25), (-2.5, 0.0, 2.25),
        (-2.7, 0.0, 2.025), (-2.7, -0.3, 2.025), (-3.0, -0.3, 2.25), (-3.0, 0.0, 2.25),
        (-2.7, 0.0, 1.8), (-2.7, -0.3, 1.8), (-3.0, -0.3, 1.8), (-3.0, 0.0, 1.8),
        (-2.7, 0.0, 1.575), (-2.7, -0.3, 1.575), (-3.0, -0.3, 1.35), (-3.0, 0.0, 1.35),
        (-2.5, 0.0, 1.125), (-2.5, -0.3, 1.125), (-2.65, -0.3, 0.9375), (-2.65, 0.0, 0.9375),
        (-2.0, 0.0, 0.9), (-2.0, -0.3, 0.9), (-1.9, -0.3, 0.6), (-1.9, 0.0, 0.6),
        # spout (101-128)
        (1.7, 0.0, 1.425), (1.7, -0.66, 1.425), (1.7, -0.66, 0.6), (1.7, 0.0, 0.6),
        (2.6, 0.0, 1.425), (2.6, -0.66, 1.425), (3.1, -0.66, 0.825), (3.1, 0.0, 0.825),
        (2.3, 0.0, 2.1), (2.3, -0.25, 2.1), (2.4, -0.25, 2.025), (2.4, 0.0, 2.025),
        (2.7, 0.0, 2.4), (2.7, -0.25, 2.4), (3.3, -0.25, 2.4), (3.3, 0.0, 2.4),
        (2.8, 0.0, 2.475), (2.8, -0.25, 2.475), (3.525, -0.25, 2.49375), (3.525, 0.0, 2.49375),
        (2.9, 0.0, 2.475), (2.9, -0.15, 2.475), (3.45, -0.15, 2.5125), (3.45, 0.0, 2.5125),
        (2.8, 0.0, 2.4), (2.8, -0.15, 2.4), (3.2, -0.15, 2.4), (3.2, 0.0, 2.4),
    ],
    dtype=np.float64,
)  # fmt: skip
"""(129, 3) float64, Newell's coordinates (z up)."""
CONTROL_POINTS.flags.writeable = False

PATCHES = np.array(
    [
        [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15],  # rim
        [12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27],  # body, upper
        [24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39],  # body, lower
        [40, 41, 42, 40, 43, 44, 45, 46, 47, 47, 47, 47, 48, 49, 50, 51],  # lid, knob
        [48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63],  # lid, outer
        [64, 64, 64, 64, 65, 66, 67, 68, 69, 70, 71, 72, 39, 38, 37, 36],  # bottom
        [73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88],  # handle, upper
        [85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100],  # handle, lower
        [101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116],  # spout
        [113, 114, 115, 116, 117, 118, 119, 120, 121, 122, 123, 124, 125, 126, 127, 128],  # tip
    ],
    dtype=np.intp,
)
"""(10, 16) indices into `CONTROL_POINTS`, row-major: entry 4 i + j is control point (i, j).

freeglut's patch index i (the first) runs along its u, j along its v.
"""
PATCHES.flags.writeable = False

PATCH_NAMES = (
    "rim", "body", "body", "lid", "lid", "bottom", "handle", "handle", "spout", "spout",
)  # fmt: skip

ROTATED_PATCHES = 6
"""The first 6 patches are drawn 4 times, turned about the up axis by 0, 90, 180, 270 degrees;
the other 4 twice, as they are and mirrored in the handle's and spout's plane of symmetry."""

Z_OFFSET = 1.575
"""glutSolidTeapot's shift along Newell's z before scaling: half the height 3.15, so that the
teapot is centred on the origin. (Old GLUT used 1.5; freeglut 3 uses 1.575.)"""
