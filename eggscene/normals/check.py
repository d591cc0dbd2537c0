"""Each object of a scene: the normals it draws against a reference, point by point.

Per object, on every vertex sample of its grid (or every vertex of a mesh) plus random
points, the normals the object draws are compared with a reference:

- egg, teapot: their analytic normals against the exact ones (`exact.exact_egg`,
  `exact.exact_teapot`);
- parametric, `derived` or `given`: the float64 normals (`parametric.derived_normals`, or the
  user's `normal` formulas) against r_u x r_v from the formulas' symbolic derivatives
  (`exact.exact_parametric`), oriented as the mesh is (its bands, outward on a closed
  surface), and at a pole its limit. The complex step and a central difference of the
  positions alone are measured against the same reference, which checks the symbolic
  derivatives independently;
- a mesh (`faceted`, `none`, or a mesh file): each vertex normal against the angle-weighted
  mean of its faces' normals (from the winding).

The exact references are computed in long double for the whole sample at once
(`extended`), and by mpmath at 50 digits where that is doubtful (a pole, whose reference is
a limit) and where the verdict is close: a point whose angle is within a factor
`CONFIRM_FACTOR` of its tolerance, and the `WORST` points reported.

Degenerate points are taken as limits, as the mesh draws them: the egg's poles and a
parametric pole by the limit of r_u x r_v; a teapot apex row (u = 0 of
`teapot.APEX_PATCHES`: the centre of the base, the top of the lid knob), which the mesh
draws as the one apex vertex, by the normal at the apex, its patch's corner (u, v) = (0, 0).
(The knob's row is not quite one point in freeglut's data, and r_v x r_u along it turns
down for 0.27 < v < 0.73: no drawn vertex lies there.)

Failures: NaN, zero-length, and inward (more than 90 degrees from the reference).

Tolerances (radians), `TOLERANCE_ULPS` ulps of float64, from the method:

- egg: 4 ulps, the analytic normals' stated accuracy (tests/unit/test_geometry_egg.py);
- teapot: 32, because its tangents come from differences of control points up to ~25 times
  longer than themselves near the tip of the spout (measured worst: 18 ulps in float64; 8 in
  float32, the control nets' rounding included);
- parametric: 64. The float64 normal is a cross product of derivatives each evaluated with a
  few roundings per operation; measured on the seed scenes (the torus, the exercise's egg as
  expanded polynomials), the worst is 21 ulps (4.7e-15 rad, near u = 1 where the egg's
  expanded quintics cancel); 64 leaves room for formulas a few times longer and is still
  1e4 below the best finite difference;
- meshes: the vertex normal must lie within the cone of its faces (its angle to their mean
  no more than the largest angle of a face to that mean, + 1e-9): a smooth normal is never
  "exact" for a polygon mesh, but one outside its faces is wrong. The cone is widened by the
  largest angle between neighbouring faces about the vertex (a smooth normal where its tilt
  is at an extreme lies past every face by about that much); on an open edge, where the
  mesh does not say how the surface goes on, it must only be in front of each of its faces.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from eggscene.geometry import egg, parametric, teapot
from eggscene.geometry.mesh import Mesh
from eggscene.normals import exact, extended
from eggscene.normals.angles import Reference, angle_between, angle_to_reference, classify
from eggscene.normals.estimators import numerical_normal

TOLERANCE_ULPS = {"egg": 4, "teapot": 32, "parametric": 64}
"""Ulps of float64 (of 1 radian) each kind of analytic normal may be off by (see above)."""
EPS = float(np.finfo(np.float64).eps)
COMPLEX_H = 1e-20
CENTRAL_H = 1e-6
WORST = 5  # worst points listed per object
CONFIRM_FACTOR = 4.0
"""mpmath confirms every point whose angle to the long-double reference lies between its
tolerance / 4 and 4 x its tolerance: long double is ~1e4 finer than any tolerance, so no
verdict outside that band can change."""
RANDOM_POINTS = 200
"""Random points per object, on top of every grid vertex."""

Exact = Callable[[np.ndarray], Reference]
"""exact(indices) -> mpmath's reference at those points of a check's sample."""


def tolerance(kind: str) -> float:
    """Radians a `kind` ("egg", "teapot", "parametric") of analytic normal may be off by."""
    return TOLERANCE_ULPS[kind] * EPS


@dataclass
class Check:
    """One object's normals against their reference.

    u, v : (P,) float64 parameters (NaN for a mesh vertex); `at` says each point in words
    drawn : (P, 3) float64, the normals the object draws there
    reference : exact outward unit normals (P,)
    tolerance : (P,) radians
    grid : (nu + 1, nv + 1) shape of the first samples when they are a parameter grid
        (several grids for the teapot: (patches, r, r)); the plot draws them as a surface
    surface : (..., 3) float64 positions of those grid samples (object space)
    exact : mpmath's reference at given indices, to confirm the close verdicts with (None:
        the reference is already as exact as it gets, a mesh's)
    confirmed : (P,) bool, the points whose reference is mpmath's
    """

    name: str
    kind: str
    normals: str
    u: np.ndarray
    v: np.ndarray
    at: list[str]
    drawn: np.ndarray
    reference: Reference
    tolerance: np.ndarray
    grid: tuple[int, ...] = ()
    surface: np.ndarray | None = None
    mesh: Mesh | None = None
    methods: dict[str, dict[str, float]] = field(default_factory=dict)
    exact: Exact | None = None
    confirmed: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.confirmed is None:
            self.confirmed = np.zeros(len(self.u), dtype=bool)
        self._measure()
        if self.exact is not None:
            self._confirm()

    def _measure(self) -> None:
        self.failures = classify(self.drawn, self.reference)
        failed = np.zeros(len(self.u), dtype=bool)
        for mask in self.failures.values():
            failed |= mask
        self.failed = failed
        # inward normals keep their angle (> pi / 2): the worst points show them
        undefined = self.failures["nan"] | self.failures["zero"]
        angles = angle_to_reference(
            np.where(undefined[:, None], self.reference.hi, self.drawn), self.reference.pair
        )
        self.angles = np.where(undefined, np.nan, angles)

    def _confirm(self) -> None:
        """mpmath's reference where the verdict or the reported worst could change."""
        a = np.nan_to_num(self.angles, nan=-1.0)
        close = (a > self.tolerance / CONFIRM_FACTOR) & (a < self.tolerance * CONFIRM_FACTOR)
        close |= np.abs(a - math.pi / 2) < 1e-6  # inward or not: a right angle
        close[np.argsort(a)[::-1][:WORST]] = True
        index = np.flatnonzero(close & ~self.confirmed)
        if not index.size:
            return
        sure = self.exact(index)
        hi, lo, pole = self.reference.hi.copy(), self.reference.lo.copy(), self.reference.pole
        hi[index], lo[index] = sure.hi, sure.lo
        pole = pole.copy()
        pole[index] = sure.pole
        self.reference = Reference(hi, lo, pole)
        self.confirmed[index] = True
        self._measure()

    @property
    def over(self) -> np.ndarray:
        """(P,) bool: finite, outward, and still beyond its tolerance."""
        return ~self.failed & (self.angles > self.tolerance)

    @property
    def ok(self) -> bool:
        return not self.failed.any() and not self.over.any()

    def summary(self) -> dict:
        defined = ~np.isnan(self.angles)
        good = self.angles[defined]
        order = np.argsort(np.where(defined, self.angles, -1.0))[::-1]
        worst = [
            {"u": _num(self.u[i]), "v": _num(self.v[i]), "at": self.at[i],
             "angle": float(self.angles[i]), "tolerance": float(self.tolerance[i])}
            for i in order[:WORST] if defined[i]
        ]  # fmt: skip
        failed_at = {k: [self.at[i] for i in np.flatnonzero(m)[:2]]
                     for k, m in self.failures.items() if m.any()}  # fmt: skip
        return {
            "name": self.name,
            "kind": self.kind,
            "normals": self.normals,
            "points": len(self.u),
            "median": float(np.median(good)) if good.size else None,
            "max": float(good.max()) if good.size else None,
            "tolerance": float(self.tolerance.max()),
            "over_tolerance": int(self.over.sum()),
            "failures": {k: int(m.sum()) for k, m in self.failures.items()},
            "failed_at": failed_at,
            "worst": worst,
            "methods": self.methods,
            "exact_points": int(self.confirmed.sum()),
            "ok": self.ok,
        }


def _num(x: float) -> float | None:
    return None if math.isnan(x) else float(x)


# ------------------------------------------------------------------------ egg and teapot


def check_egg(name: str, resolution: int, random: int, seed: int) -> Check:
    n = resolution
    gu, gv = np.meshgrid(np.arange(n + 1) / n, np.arange(n + 1) / n, indexing="ij")
    rng = np.random.default_rng(seed)
    u = np.r_[gu.ravel(), rng.random(random)]
    v = np.r_[gv.ravel(), rng.random(random)]
    at = _at(u, v, gu.size)
    reference, confirmed = extended.reference(
        *extended.egg(u, v), lambda k: exact.exact_egg(u[k], v[k])
    )
    return Check(name, "egg", "analytic", u, v, at, egg.normal(u, v), reference,
                 np.full(u.size, tolerance("egg")), gu.shape, egg.position(gu, gv),
                 exact=lambda k: exact.exact_egg(u[k], v[k]), confirmed=confirmed)  # fmt: skip


def check_teapot(name: str, resolution: int, size: float, random: int, seed: int) -> Check:
    r = resolution
    t = np.linspace(0.0, 1.0, r)
    gp, gu, gv = np.meshgrid(np.arange(teapot.PATCH_COUNT), t, t, indexing="ij")
    rng = np.random.default_rng(seed)
    p = np.r_[gp.ravel(), rng.integers(0, teapot.PATCH_COUNT, random)]
    u = np.r_[gu.ravel(), rng.random(random)]
    v = np.r_[gv.ravel(), rng.random(random)]
    at = [f"patch {pi} u={ui:.4g} v={vi:.4g}" for pi, ui, vi in zip(p, u, v, strict=True)]
    points, normals = teapot.evaluate(p, u, v, size=size)
    # an apex row is drawn as its apex, the patch's corner: the reference is the normal there
    v_ref = np.where(np.isin(p, teapot.APEX_PATCHES) & (u == 0), 0.0, v)
    nets = teapot.CONTROL_NETS[p]

    def sure(k: np.ndarray) -> Reference:
        return exact.exact_teapot(nets[k], u[k], v_ref[k])

    reference, confirmed = extended.reference(*extended.teapot(nets, u, v_ref), sure)
    return Check(name, "teapot", "analytic", u, v, at, normals, reference,
                 np.full(u.size, tolerance("teapot")), gp.shape,
                 points[: gp.size].reshape(*gp.shape, 3), exact=sure,
                 confirmed=confirmed)  # fmt: skip


def _at(u: np.ndarray, v: np.ndarray, grid_points: int) -> list[str]:
    return [f"{'vertex' if k < grid_points else 'random'} (u, v) = ({a:.6g}, {b:.6g})"
            for k, (a, b) in enumerate(zip(u, v, strict=True))]  # fmt: skip


# ------------------------------------------------------------------------------ parametric


def check_parametric(name: str, shape: object, random: int, seed: int) -> Check:
    """Derived or given normals of a parametric shape (see the module docstring)."""
    g = parametric.grid(shape)
    (u0, u1), (v0, v1) = shape.u_range, shape.v_range
    nu, nv = shape.grid
    gu, gv = np.meshgrid(g.u, g.v, indexing="ij")
    rng = np.random.default_rng(seed)
    u = np.r_[gu.ravel(), u0 + (u1 - u0) * rng.random(random)]
    v = np.r_[gv.ravel(), v0 + (v1 - v0) * rng.random(random)]
    i = np.clip(np.floor((u - u0) / (u1 - u0) * nu), 0, nu - 1).astype(int)
    j = np.clip(np.floor((v - v0) / (v1 - v0) * nv), 0, nv - 1).astype(int)
    i[: gu.size], j[: gu.size] = np.divmod(np.arange(gu.size), nv + 1)  # grid: its own sample
    flip = g.flip[i, j].astype(np.float64)  # the orientation of the cell each point is in
    if shape.normals == "given":
        drawn = parametric.given_normal(shape, u, v)
    else:
        n = parametric.cross(shape, u, v) * flip[:, None]
        drawn = parametric._unit(n)  # noqa: SLF001  (the mesh's own normalisation)
        grid_normals = parametric.derived_normals(shape, g)  # poles: their limit normals
        drawn[: gu.size] = grid_normals[g.vertex.ravel()]

    def sure(k: np.ndarray) -> Reference:
        return exact.exact_parametric(shape, u[k], v[k], g.flip)

    reference, confirmed = extended.reference(*extended.parametric(shape, u, v, g.flip), sure)
    check = Check(name, "parametric", shape.normals, u, v, _at(u, v, gu.size), drawn,
                  reference, np.full(u.size, tolerance("parametric")), gu.shape,
                  parametric.position(shape, gu, gv), exact=sure,
                  confirmed=confirmed)  # fmt: skip
    check.methods = _numerical(shape, u, v, check.reference)
    return check


def _numerical(shape: object, u: np.ndarray, v: np.ndarray,
               reference: Reference) -> dict[str, dict[str, float]]:  # fmt: skip
    """Median and max angle of normals from the positions alone (complex step, central
    difference) to the reference, poles left out: an independent check of the derivatives."""

    def position(a: np.ndarray, b: np.ndarray, dtype: np.dtype) -> np.ndarray:
        return parametric.position(shape, a, b)

    out = {}
    for method, h in (("complex", COMPLEX_H), ("central", CENTRAL_H)):
        n = numerical_normal(position, u, v, method, h, np.float64)
        side = np.sign(np.sum(n * reference.hi, axis=-1))
        n = n * np.where(side < 0, -1.0, 1.0)[:, None]
        ok = ~reference.pole & np.isfinite(n).all(axis=1) & (np.abs(n).sum(axis=1) > 0)
        angles = angle_to_reference(n[ok], (reference.hi[ok], reference.lo[ok]))
        out[f"{method} h={h:g}"] = (
            {"median": float(np.median(angles)), "max": float(angles.max())} if angles.size else {}
        )
    return out


# ----------------------------------------------------------------------------------- meshes


def check_mesh(name: str, kind: str, normals: str, mesh: Mesh) -> Check:
    """Each vertex normal of `mesh` against the angle-weighted mean of its faces' normals."""
    p = mesh.positions.astype(np.float64)
    tri = mesh.triangles.astype(np.int64)
    faces = mesh.face_normals()
    mean = np.zeros_like(p)
    for k in range(3):
        a, b, c = p[tri[:, k]], p[tri[:, (k + 1) % 3]], p[tri[:, (k + 2) % 3]]
        corner = angle_between(b - a, c - a)
        np.add.at(mean, tri[:, k], faces * corner[:, None])
    length = np.linalg.norm(mean, axis=1, keepdims=True)
    mean = mean / np.where(length > 0, length, 1.0)
    spread = np.zeros(len(p))
    for k in range(3):
        np.maximum.at(spread, tri[:, k], angle_between(faces, mean[tri[:, k]]))
    # A smooth surface's normal at a vertex may lie past the cone of its faces by as much as
    # the faces turn from one to the next (where the normal's tilt is at its extreme, as the
    # teapot's foot, the exported teapot read back as a mesh): the cone is widened by the
    # largest angle between neighbouring faces around the vertex.
    curvature, edge = _turning(tri, faces, len(p))
    tolerance = spread + curvature + 1e-9
    # On an open edge the surface's continuation is not in the mesh: a smooth normal there
    # (the teapot's lid and rim rows) turns past its faces towards the open side, so only
    # its side is judged: in front of every one of its faces.
    tolerance[edge] = np.maximum(tolerance[edge], math.pi / 2 - spread[edge])
    reference = Reference(mean, np.zeros_like(mean), np.zeros(len(p), dtype=bool))
    nan = np.full(len(p), np.nan)
    at = [f"vertex {k} ({x:.4g}, {y:.4g}, {z:.4g})" for k, (x, y, z) in enumerate(p)]
    check = Check(name, kind, normals, nan, nan, at, mesh.normals.astype(np.float64),
                  reference, tolerance)  # fmt: skip
    check.mesh = mesh
    return check


def _turning(tri: np.ndarray, faces: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Per vertex of the (T, 3) triangles `tri` with unit normals `faces` (T, 3): the largest
    angle between the two triangles of an edge through it, (count,) radians; and whether it
    is on an open edge (one that only one triangle has: the vertices as drawn, so that a
    file's seam of split normals is one)."""
    t = np.arange(len(tri))
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    owner = np.concatenate([t, t, t])
    unique, where, seen = np.unique(edges, axis=0, return_inverse=True, return_counts=True)
    where = where.reshape(-1)
    order = np.argsort(where, kind="stable")
    first = np.searchsorted(where[order], np.arange(len(unique)))
    a = owner[order[first]]
    b = owner[order[np.minimum(first + 1, len(order) - 1)]]
    shared = seen >= 2  # (an edge of three or more triangles: its first two)
    dihedral = np.where(shared, angle_between(faces[a], faces[b]), 0.0)
    turning = np.zeros(count)
    for k in range(2):  # the edges through the vertex
        np.maximum.at(turning, unique[:, k], dihedral)
    open_edge = np.zeros(count, dtype=bool)
    open_edge[unique[seen == 1].reshape(-1)] = True
    return turning, open_edge


# ------------------------------------------------------------------------------ the scene


def check_scene(scene: object, random: int = RANDOM_POINTS, seed: int = 0,
                step: Callable[[str], None] | None = None) -> list[Check]:  # fmt: skip
    """One Check per object that draws a shape (a shape drawn twice is checked once);
    `step(name)` is called as each object starts."""
    from eggscene import geometry

    checks, seen = [], set()
    for item in scene.draw_items():
        node, shape = item.node, item.node.shape
        if step:
            step(node.name)
        if shape in seen:
            continue
        if shape.kind == "egg" and shape.normals == "analytic":
            check = check_egg(node.name, shape.resolution, random, seed)
        elif shape.kind == "teapot" and shape.normals == "analytic":
            check = check_teapot(node.name, shape.resolution, shape.size, random, seed)
        elif shape.kind == "parametric" and shape.normals in ("derived", "given"):
            check = check_parametric(node.name, shape, random, seed)
        else:
            check = check_mesh(node.name, shape.kind, shape.normals,
                               geometry.build(shape, np.float64))  # fmt: skip
        seen.add(shape)
        checks.append(check)
    return checks


def report(checks: Sequence[Check]) -> dict:
    """Every check's summary, and whether all passed: what --json writes."""
    objects = [c.summary() for c in checks]
    return {"objects": objects, "ok": all(o["ok"] for o in objects)}
