"""The grader's random inputs to `light_term`: every light type, both sides of N.L, grazing
angles, highlights, inside and outside cones; packed for the GPU probe (`gl.probe`).

No input makes GLSL itself undefined for a correct function: shininess >= 1 (no pow(0, 0)),
spot cutoffs <= 70 degrees (-L.D > 0.34 inside a cone), unit N and V, lights at least 0.5
from the point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TYPES = ("point", "directional", "spot")


@dataclass(frozen=True, eq=False)
class Inputs:
    """N inputs, float64, eye space. `kind` (N,) indexes TYPES; `position` (N, 4) (w = 0:
    directional); colours and vectors (N, 3); scalars (N,)."""

    kind: np.ndarray
    position: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    constant: np.ndarray
    linear: np.ndarray
    quadratic: np.ndarray
    spot_direction: np.ndarray
    cos_cutoff: np.ndarray
    exponent: np.ndarray
    ka: np.ndarray
    kd: np.ndarray
    ks: np.ndarray
    ke: np.ndarray
    shininess: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    view: np.ndarray

    def __len__(self) -> int:
        return len(self.kind)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _perpendicular(rng: np.random.Generator, u: np.ndarray) -> np.ndarray:
    """A random unit vector at right angles to each unit row of `u`."""
    w = rng.normal(size=u.shape)
    w -= np.einsum("ij,ij->i", w, u)[:, None] * u
    return _unit(w)


def random_inputs(count: int = 8192, seed: int = 22) -> Inputs:
    """`count` inputs, the same for the same seed."""
    rng = np.random.default_rng(seed)
    kind = rng.integers(0, 3, count)
    directional, spot = kind == 1, kind == 2
    point = np.column_stack([rng.uniform(-4, 4, count), rng.uniform(-4, 4, count),
                             rng.uniform(-25, -5, count)])  # fmt: skip
    infinite = rng.random(count) < 0.25
    view = np.where(infinite[:, None], [0.0, 0.0, 1.0], _unit(-point))
    towards = _unit(rng.normal(size=(count, 3)))  # L
    distance = np.exp(rng.uniform(np.log(0.5), np.log(15.0), count))
    position = np.column_stack([point + towards * distance[:, None], np.ones(count)])
    position[directional] = np.column_stack([towards[directional], np.zeros(directional.sum())])
    # N.L: both sides, a share grazing; a share near the highlight (N between L and V)
    n_dot_l = rng.uniform(-1, 1, count)
    grazing = rng.random(count) < 0.15
    n_dot_l[grazing] = rng.uniform(-0.03, 0.03, grazing.sum())
    normal = _unit(n_dot_l[:, None] * towards
                   + np.sqrt(1 - n_dot_l**2)[:, None] * _perpendicular(rng, towards))
    highlight = (rng.random(count) < 0.25) & ~grazing
    near = _unit(towards + view) + 0.15 * rng.normal(size=(count, 3))
    normal[highlight] = _unit(near[highlight])
    constant = np.where(directional, 1.0, rng.uniform(0.3, 1.5, count))
    linear = np.where(directional, 0.0, rng.uniform(0.0, 0.3, count))
    quadratic = np.where(directional, 0.0, rng.uniform(0.0, 0.05, count))
    # a spot's axis: half inside the cone, half outside
    cutoff = np.radians(rng.uniform(10, 70, count))
    inside = rng.random(count) < 0.5
    off = np.where(inside, rng.uniform(0, 0.95, count) * cutoff,
                   np.minimum(rng.uniform(1.05, 2.5, count) * cutoff, np.radians(170)))
    axis = _unit(np.cos(off)[:, None] * -towards
                 + np.sin(off)[:, None] * _perpendicular(rng, towards))
    spot_direction = np.where(spot[:, None], axis, 0.0)
    cos_cutoff = np.where(spot, np.cos(cutoff), -1.0)
    exponent = np.where(spot & (rng.random(count) < 0.75), rng.uniform(1, 40, count), 0.0)
    colour = lambda low, high: rng.uniform(low, high, (count, 3))  # noqa: E731
    return _as_float32(Inputs(
        kind=kind, position=position, ambient=colour(0, 0.6), diffuse=colour(0, 1),
        specular=colour(0, 1), constant=constant, linear=linear, quadratic=quadratic,
        spot_direction=spot_direction, cos_cutoff=cos_cutoff, exponent=exponent,
        ka=colour(0, 1), kd=colour(0, 1), ks=colour(0, 1), ke=colour(0, 1),
        shininess=np.exp(rng.uniform(0, np.log(120), count)),
        point=point, normal=normal, view=view,
    ))  # fmt: skip


def _as_float32(x: Inputs) -> Inputs:
    """`x` rounded to what the GPU is given, so that the reference sees the same inputs (an
    input on a cone's edge or at N.L = 0 stays on the same side)."""
    values = {name: getattr(x, name) for name in x.__dataclass_fields__}
    return Inputs(**{name: v if name == "kind" else v.astype(np.float32).astype(np.float64)
                     for name, v in values.items()})  # fmt: skip


def pack(x: Inputs) -> np.ndarray:
    """(N, 12, 4) float32, as `eggscene.gl.probe` takes them (`probe_vertex.glsl`)."""
    zero = np.zeros(len(x))

    def v4(xyz: np.ndarray, w: np.ndarray) -> np.ndarray:
        return np.column_stack([xyz, w])

    return np.stack([
        x.position, v4(x.ambient, x.constant), v4(x.diffuse, x.linear),
        v4(x.specular, x.quadratic), v4(x.spot_direction, x.cos_cutoff),
        v4(x.ka, x.exponent), v4(x.kd, x.shininess), v4(x.ks, zero), v4(x.ke, zero),
        v4(x.point, zero), v4(x.normal, zero), v4(x.view, zero),
    ], axis=1).astype(np.float32)  # fmt: skip
