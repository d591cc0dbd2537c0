"""`python -m tools.normals SCENE`: check the normals of every object a scene draws.

Per object, on every vertex sample of its grid (or every vertex of a mesh) plus random
points, the normals the object draws are compared with a reference:

- egg, teapot: their analytic normals against the exact ones (`tools.numerics.exact_egg`,
  `exact_teapot`, mpmath at 50 digits), as `python -m tools.normals` does;
- parametric, `derived` or `given`: the float64 normals (`parametric.derived_normals`, or the
  user's `normal` formulas) against r_u x r_v evaluated by mpmath at 50 digits from the
  formulas' symbolic derivatives (`expression.mpmath_backend`), oriented as the mesh is (its
  bands, outward on a closed surface), and at a pole the limit 1e-20 inside. The complex
  step and a central difference of the positions alone are measured against the same
  reference, which checks the symbolic derivatives independently;
- a mesh (`faceted`, `none`, or a mesh file): each vertex normal against the angle-weighted
  mean of its faces' normals (from the winding).

Failures: NaN, zero-length, and inward (more than 90 degrees from the reference).

Tolerances (radians), from the method:

- egg, teapot: `tools.normals_study.TOLERANCE_ULPS` (4 and 32 ulps of float64);
- parametric: `PARAMETRIC_TOLERANCE_ULPS` ulps of float64. The float64 normal is a cross
  product of derivatives each evaluated with a few roundings per operation; measured on the
  seed scenes (the torus, the exercise's egg as expanded polynomials), the worst is 21 ulps
  (4.7e-15 rad, near u = 1 where the egg's expanded quintics cancel); 64 leaves room for
  formulas a few times longer and is still 1e4 below the best finite difference;
- meshes: the vertex normal must lie within the cone of its faces (its angle to their mean
  no more than the largest angle of a face to that mean, + 1e-9): a smooth normal is never
  "exact" for a polygon mesh, but one outside its faces is wrong.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from eggscene.config import expression as ex
from eggscene.geometry import egg, parametric, teapot
from eggscene.geometry.mesh import Mesh
from tools import _report, numerics
from tools.normals_study import TOLERANCE_ULPS

PARAMETRIC_TOLERANCE_ULPS = 64
EPS = float(np.finfo(np.float64).eps)
POLE_STEP = 1e-20  # the reference's limit at a pole: evaluated this far inside (parameter)
COMPLEX_H = 1e-20
CENTRAL_H = 1e-6
WORST = 5  # worst points listed per object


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
    """

    name: str
    kind: str
    normals: str
    u: np.ndarray
    v: np.ndarray
    at: list[str]
    drawn: np.ndarray
    reference: numerics.Reference
    tolerance: np.ndarray
    grid: tuple[int, ...] = ()
    surface: np.ndarray | None = None
    mesh: Mesh | None = None
    methods: dict[str, dict[str, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.failures = numerics.classify(self.drawn, self.reference)
        failed = np.zeros(len(self.u), dtype=bool)
        for mask in self.failures.values():
            failed |= mask
        self.failed = failed
        # inward normals keep their angle (> pi / 2): the worst points show them
        undefined = self.failures["nan"] | self.failures["zero"]
        angles = numerics.angle_to_reference(
            np.where(undefined[:, None], self.reference.hi, self.drawn), self.reference.pair
        )
        self.angles = np.where(undefined, np.nan, angles)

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
    tol = numerics.ANALYTIC_TOLERANCE_ULPS * EPS
    return Check(name, "egg", "analytic", u, v, at, egg.normal(u, v), numerics.exact_egg(u, v),
                 np.full(u.size, tol), gu.shape, egg.position(gu, gv))  # fmt: skip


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
    reference = numerics.exact_teapot(teapot.CONTROL_NETS[p], u, v)
    tol = np.full(u.size, TOLERANCE_ULPS["teapot"] * EPS)
    return Check(name, "teapot", "analytic", u, v, at, normals, reference, tol, gp.shape,
                 points[: gp.size].reshape(*gp.shape, 3))  # fmt: skip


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
    reference = exact_parametric(shape, u, v, g.flip)
    at = _at(u, v, gu.size)
    tol = np.full(u.size, PARAMETRIC_TOLERANCE_ULPS * EPS)
    check = Check(name, "parametric", shape.normals, u, v, at, drawn, reference, tol,
                  gu.shape, parametric.position(shape, gu, gv))  # fmt: skip
    check.methods = _numerical(shape, u, v, reference)
    return check


def exact_parametric(shape: object, u: np.ndarray, v: np.ndarray,
                     cell_flip: np.ndarray) -> numerics.Reference:  # fmt: skip
    """r_u x r_v at (u, v), unit, mpmath at `numerics.EXACT_DIGITS` digits, from the symbolic
    derivatives, times the +-1 orientation of the grid cell it is in (`cell_flip`, the grid's
    per-sample flip, whose [i, j] is cell (i, j)'s); where it vanishes (a pole), its limit
    `POLE_STEP` inside the domain, oriented as the cell on that side."""
    import mpmath

    s = parametric.of(shape)
    (u0, u1), (v0, v1) = shape.u_range, shape.v_range
    backend = ex.mpmath_backend()
    nu, nv = shape.grid
    out, pole = [], np.zeros(u.size, dtype=bool)
    with mpmath.workdps(numerics.EXACT_DIGITS):

        def partials(a: object, b: object) -> tuple[list, list]:
            return ([ex.evaluate(t, a, b, backend) for t in s.r_u],
                    [ex.evaluate(t, a, b, backend) for t in s.r_v])  # fmt: skip

        for k, (a, b) in enumerate(zip(u.tolist(), v.tolist(), strict=True)):
            tu, tv = (a - u0) / (u1 - u0) * nu, (b - v0) / (v1 - v0) * nv  # in cells
            ci, cj = min(max(math.floor(tu), 0), nu - 1), min(max(math.floor(tv), 0), nv - 1)
            a, b = mpmath.mpf(a), mpmath.mpf(b)
            r_u, r_v = partials(a, b)
            n = numerics._cross(r_u, r_v)  # noqa: SLF001
            size_u, size_v = (mpmath.sqrt(mpmath.fsum(c * c for c in x)) for x in (r_u, r_v))
            if mpmath.sqrt(mpmath.fsum(c * c for c in n)) <= mpmath.mpf("1e-35") * (
                    size_u**2 + size_v**2) or all(c == 0 for c in n):  # fmt: skip
                pole[k] = True
                step = mpmath.mpf(POLE_STEP)
                if size_v <= size_u:  # a collapsed row: step along u, into the domain
                    up = tu < nu / 2
                    a = a + (step if up else -step) * (u1 - u0)
                    ci = min(max(math.ceil(tu) if up else math.ceil(tu) - 1, 0), nu - 1)
                else:
                    up = tv < nv / 2
                    b = b + (step if up else -step) * (v1 - v0)
                    cj = min(max(math.ceil(tv) if up else math.ceil(tv) - 1, 0), nv - 1)
                n = numerics._cross(*partials(a, b))  # noqa: SLF001
            length = mpmath.sqrt(mpmath.fsum(c * c for c in n))
            out.append(
                [c * int(cell_flip[ci, cj]) / length if length else mpmath.mpf(0) for c in n]
            )
    hi, lo = numerics._split(out)  # noqa: SLF001
    return numerics.Reference(hi, lo, pole)


def _numerical(shape: object, u: np.ndarray, v: np.ndarray,
               reference: numerics.Reference) -> dict[str, dict[str, float]]:  # fmt: skip
    """Median and max angle of normals from the positions alone (complex step, central
    difference) to the reference, poles left out: an independent check of the derivatives."""

    def position(a: np.ndarray, b: np.ndarray, dtype: np.dtype) -> np.ndarray:
        return parametric.position(shape, a, b)

    out = {}
    for method, h in (("complex", COMPLEX_H), ("central", CENTRAL_H)):
        n = numerics.numerical_normal(position, u, v, method, h, np.float64)
        side = np.sign(np.sum(n * reference.hi, axis=-1))
        n = n * np.where(side < 0, -1.0, 1.0)[:, None]
        ok = ~reference.pole & np.isfinite(n).all(axis=1) & (np.abs(n).sum(axis=1) > 0)
        angles = numerics.angle_to_reference(n[ok], (reference.hi[ok], reference.lo[ok]))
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
        corner = numerics.angle_between(b - a, c - a)
        np.add.at(mean, tri[:, k], faces * corner[:, None])
    length = np.linalg.norm(mean, axis=1, keepdims=True)
    mean = mean / np.where(length > 0, length, 1.0)
    spread = np.zeros(len(p))
    for k in range(3):
        np.maximum.at(spread, tri[:, k], numerics.angle_between(faces, mean[tri[:, k]]))
    reference = numerics.Reference(mean, np.zeros_like(mean), np.zeros(len(p), dtype=bool))
    nan = np.full(len(p), np.nan)
    at = [f"vertex {k} ({x:.4g}, {y:.4g}, {z:.4g})" for k, (x, y, z) in enumerate(p)]
    check = Check(name, kind, normals, nan, nan, at, mesh.normals.astype(np.float64),
                  reference, spread + 1e-9)  # fmt: skip
    check.mesh = mesh
    return check


# ------------------------------------------------------------------------------ the scene


def check_scene(scene: object, random: int = 200, seed: int = 0,
                progress: _report.Progress | None = None) -> list[Check]:  # fmt: skip
    """One Check per object that draws a shape (a shape drawn twice is checked once)."""
    from eggscene import geometry

    checks, seen = [], {}
    for item in scene.draw_items():
        node, shape = item.node, item.node.shape
        if progress:
            progress.step(node.name)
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
        seen[shape] = check
        checks.append(check)
    return checks


def report(checks: Sequence[Check]) -> dict:
    objects = [c.summary() for c in checks]
    return {"objects": objects, "ok": all(o["ok"] for o in objects)}


def print_report(data: dict) -> None:
    for o in data["objects"]:
        f = o["failures"]
        print(f"\n{o['name']} ({o['kind']}, normals: {o['normals']}): {o['points']} points, "
              f"angle median {_report.fmt(o['median'])} max {_report.fmt(o['max'])} rad "
              f"(tolerance {_report.fmt(o['tolerance'])}); "
              f"NaN {f['nan']}, zero {f['zero']}, inward {f['inward']}")  # fmt: skip
        for method, m in o["methods"].items():
            if m:
                print(f"  positions alone, {method}: median {_report.fmt(m['median'])} "
                      f"max {_report.fmt(m['max'])} rad")  # fmt: skip
        rows = [[w["at"], w["angle"], w["tolerance"]] for w in o["worst"]]
        if rows:
            print(_report.table(["worst points", "angle (rad)", "tolerance"], rows))
        for kind, where in o["failed_at"].items():
            print(f"  {kind}, e.g. at: " + "; ".join(where))
        verdict = "ok" if o["ok"] else "FAIL"
        why = []
        if f["nan"] or f["zero"] or f["inward"]:
            why.append(f"{f['nan'] + f['zero'] + f['inward']} NaN, zero or inward normals")
        if o["over_tolerance"]:
            why.append(f"{o['over_tolerance']} points beyond the tolerance")
        print(f"  {verdict}" + (": " + ", ".join(why) if why else ""))
    print(
        "\nOK: every object's normals are within tolerance"
        if data["ok"]
        else "\nFAIL: " + ", ".join(o["name"] for o in data["objects"] if not o["ok"])
    )


# ------------------------------------------------------------------------------- the plot


ERROR_RANGE = (1e-17, math.pi)
UNDEFINED_COLOUR = "cyan"  # a NaN or zero normal


def plot(checks: Sequence[Check], path: str) -> None:
    """Each object's surface coloured by its normal's angle error (log scale; an inward normal
    near pi, the top colour), seen from +x as the seed scenes' cameras are; a cell with a NaN
    or zero normal at a corner in cyan."""
    plt = _report.pyplot()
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
    fig.savefig(path, dpi=110)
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


# ------------------------------------------------------------------------------ the command


def main(args: object) -> int:
    """`python -m tools.normals SCENE [--object ...]`: 0 when every object passes, 1 if not,
    2 when the scene cannot be loaded."""
    import sys

    from eggscene.config.loader import load_scene
    from eggscene.errors import SceneError

    try:
        scene = load_scene(args.scene, args.set)
    except SceneError as error:
        print(f"tools.normals: {error}", file=sys.stderr)
        return 2
    count = len(scene.draw_items())
    progress = _report.Progress("normals", count, quiet=args.quiet)
    checks = check_scene(scene, args.random, args.seed, progress)
    progress.done()
    data = report(checks)
    if args.json is not None:
        _report.write_json(data, args.json)
    if args.json != "-":
        print(f"Normals of {args.scene}: the angle of each drawn normal to the exact one; "
              f"every grid vertex and {args.random} random points per object.")  # fmt: skip
        print_report(data)
    if args.plot:
        plot(checks, args.plot)
    return 0 if data["ok"] else 1
