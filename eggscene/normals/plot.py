"""`eggscene normals --plot`: each object's surface coloured by its normals' error."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import BinaryIO

import numpy as np

from eggscene.normals.check import Check
from eggscene.plotting import pyplot

ERROR_RANGE = (1e-17, math.pi)
UNDEFINED_COLOUR = "cyan"  # a NaN or zero normal


def plot(checks: Sequence[Check], file: BinaryIO) -> None:
    """Each object's surface coloured by its normal's angle error (log scale; an inward normal
    near pi, the top colour), seen from +x as the seed scenes' cameras are; a cell with a NaN
    or zero normal at a corner in cyan."""
    plt = pyplot()
    from matplotlib import cm, colors
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(5.5 * len(checks), 5.5))
    norm = colors.LogNorm(*ERROR_RANGE)
    cmap = plt.get_cmap("inferno")
    for k, c in enumerate(checks):
        ax = fig.add_subplot(1, len(checks), k + 1, projection="3d")
        # inward: their angle (near pi, the top colour); NaN or zero: no direction, cyan
        error = np.where(np.isnan(c.angles), np.inf, np.clip(c.angles, *ERROR_RANGE))
        quads, values = _polygons(c, error)
        face = cmap(norm(np.minimum(values, math.pi)))
        face[np.isinf(values)] = colors.to_rgba(UNDEFINED_COLOUR)
        poly = Poly3DCollection(quads[:, :, [0, 2, 1]], facecolors=face, edgecolors="none")
        ax.add_collection3d(poly)
        lo, hi = quads.reshape(-1, 3).min(axis=0), quads.reshape(-1, 3).max(axis=0)
        mid, half = (lo + hi) / 2, (hi - lo).max() / 2
        for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid[[0, 2, 1]], strict=True):
            setter(m - half, m + half)
        ax.set_box_aspect((1, 1, 1))  # equal limits and an equal box: the egg keeps its shape
        ax.set_xlabel("x"), ax.set_ylabel("z"), ax.set_zlabel("y")
        ax.view_init(elev=20, azim=-20)
        f = c.summary()["failures"]
        ax.set_title(f"{c.name} ({c.kind}, normals: {c.normals})\n"
                     f"NaN {f['nan']}, zero {f['zero']}, inward {f['inward']}",
                     fontsize=10)  # fmt: skip
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=fig.axes, shrink=0.7,
                 label="angle to the exact normal (rad); cyan: NaN or zero")  # fmt: skip
    fig.savefig(file, format="png", dpi=110)
    plt.close(fig)


def _polygons(c: Check, error: np.ndarray, most: int = 96) -> tuple[np.ndarray, np.ndarray]:
    """(Q, 3 or 4, 3) polygons and their error (the worst of their corners)."""
    if c.mesh is not None:
        tri = c.mesh.triangles.astype(np.int64)
        return c.mesh.positions.astype(np.float64)[tri], error[tri].max(axis=1)
    grids = c.surface.reshape(-1, *c.grid[-2:], 3)
    errs = error[: int(np.prod(c.grid))].reshape(-1, *c.grid[-2:])
    quads, values = [], []
    for p, e in zip(grids, errs, strict=True):
        step = max(1, math.ceil((max(p.shape[:2]) - 1) / most))
        ii = np.r_[np.arange(0, p.shape[0] - 1, step), p.shape[0] - 1]
        jj = np.r_[np.arange(0, p.shape[1] - 1, step), p.shape[1] - 1]
        ii, jj = np.unique(ii), np.unique(jj)
        p, e = p[np.ix_(ii, jj)], e[np.ix_(ii, jj)]
        corners = [p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]]
        quads.append(np.stack(corners, axis=2).reshape(-1, 4, 3))
        values.append(np.maximum.reduce([e[:-1, :-1], e[1:, :-1], e[1:, 1:], e[:-1, 1:]]).ravel())
    return np.concatenate(quads), np.concatenate(values)
