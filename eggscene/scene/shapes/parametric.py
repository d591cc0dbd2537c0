"""`shape: parametric`: a surface of the user's own formulas in u and v
(`eggscene.geometry.parametric`, the formulas read by `eggscene.expression`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from eggscene.expression import ExpressionError, Node, bounded, derivative, parse, program, uses
from eggscene.options import PARAMETRIC_NORMALS
from eggscene.scene.fields import Checks, Choice, Expression, Field, Grid, Number, Table, Vector
from eggscene.scene.shape import EXTENT_LIMIT, Shape

if TYPE_CHECKING:
    from eggscene.geometry.mesh import Mesh


@dataclass(frozen=True)
class Parametric(Shape):
    """x, y, z: formulas (sources) in u and v, object space, over `u_range` x `v_range` on a
    `grid` of (nu, nv) steps; `normals` derived, given (the `normal` formulas), faceted or
    none."""

    kind: ClassVar[str] = "parametric"
    x: str = ""
    y: str = ""
    z: str = ""
    u_range: tuple[float, float] = (0.0, 1.0)
    v_range: tuple[float, float] = (0.0, 1.0)
    grid: tuple[int, int] = (64, 64)
    normals: str = "derived"
    normal: tuple[str, ...] = ()

    def vertex_count(self) -> int:
        """At most: the grid's (nu + 1)(nv + 1) before welding, three a triangle faceted."""
        nu, nv = self.grid
        return 6 * nu * nv if self.normals == "faceted" else (nu + 1) * (nv + 1)

    def build(self, dtype: type) -> Mesh:
        from eggscene.geometry import parametric

        return parametric.mesh(self, dtype=dtype)

    def coarse(self) -> Parametric:
        return Parametric(self.x, self.y, self.z, self.u_range, self.v_range, (16, 16),
                          "none", self.normal)  # fmt: skip


# Operations (distinct nodes of the formulas and the derivatives a build evaluates, times the
# grid's points) one shape may cost: about 5 s of numpy on one core (measured: ~4e8 a second
# at 2048 x 2048), refused at `check` rather than found out by a render that never ends.
MAX_OPERATIONS = 2_000_000_000


def _check_parametric(c: Checks) -> None:
    """`normal` goes with `normals: given` (and it needs one); each parameter range has
    two different ends within +-EXTENT_LIMIT; the surface depends on both u and v; its
    evaluation is within MAX_OPERATIONS; `x`, `y`, `z` (and a given `normal`) are finite and
    within +-EXTENT_LIMIT at every grid point (float32 vertices)."""
    given = c.values.get("normals") == "given"
    if given and not c.given("normal"):
        c.error("normals", "normals: given needs a normal",
                'add normal: ["ex", "ey", "ez"], three formulas in u and v')
    elif c.given("normal") and not given and c.values.get("normals") is not None:
        c.warn("normal", f"normal is ignored with normals: {c.values['normals']}",
               "write normals: given to draw your own normals")
    for key in ("u", "v"):
        low, high = c.values[f"{key}_range"]
        if low == high:
            c.error(key, f"the range [{low:g}, {high:g}] is empty", f"e.g. {key}: [0, 1]")
            c.values[f"{key}_range"] = (0.0, 1.0)
    keys = ["x", "y", "z"] + (["normal"] if given else [])
    if any(not c.values.get(k) for k in keys):
        return  # a formula that could not be read is reported already
    r = [parse(c.values[k]) for k in ("x", "y", "z")]
    lost = [name for name in ("u", "v") if not any(name in uses(t) for t in r)]
    if lost:
        c.error(None, f"the surface has no area: none of x, y, z depends on {lost[0]}",
                f"a surface needs both u and v, e.g. z: {lost[0]}")
        return
    if not _within_budget(c, r, given):
        return
    u, v = c.values["u_range"], c.values["v_range"]
    boxes = (tuple(sorted(u)), tuple(sorted(v)))
    sources = [s for k in keys for s in (c.values[k] if k == "normal" else (c.values[k],))]
    if all(bounded(parse(s), *boxes, limit=EXTENT_LIMIT) for s in sources):
        return  # proven finite everywhere, without numpy (`check` imports none)
    from eggscene.geometry.parametric import nonfinite  # numpy

    for found in nonfinite(c.values, keys, EXTENT_LIMIT):
        c.error_in(found.key, found.item, found.offset, found.message,
                   "keep the formula finite, within +-1e30 (float32 vertices), on the whole "
                   "grid: change the range, or guard it (e.g. sqrt(abs(...)), max(..., 1e-9))")


def _within_budget(c: Checks, r: list[Node], given: bool) -> bool:
    """Whether building the shape costs at most MAX_OPERATIONS (reported if not)."""
    nu, nv = c.values["grid"]
    points = (nu + 1) * (nv + 1)
    normals = c.values.get("normals")
    roots = list(r)
    if normals == "derived":  # r_u and r_v at every vertex (r_uv only along pole rows)
        memo_u: dict = {}
        memo_v: dict = {}
        for key, t in zip(("x", "y", "z"), r, strict=True):
            try:
                roots += [derivative(t, "u", memo_u), derivative(t, "v", memo_v)]
            except ExpressionError as error:  # a constant of the derivative overflows
                c.error_in(key, None, error.offset, f"its derivative: {error.message}",
                           "derived normals differentiate the formula: keep its constants "
                           "small enough that their products stay finite, or give normals")
                return False
    elif given:
        roots += [parse(s) for s in c.values["normal"]]
    operations = program(roots).size * points
    if operations <= MAX_OPERATIONS:
        return True
    what = "and their derivatives " if normals == "derived" else ""
    c.error("resolution" if c.given("resolution") else None,
            f"the formulas {what}cost {program(roots).size:,} operations a point, "
            f"{operations:.2g} on the {nu} x {nv} grid, over the budget of "
            f"{MAX_OPERATIONS:.0e}", "lower the resolution, or simplify the formulas")
    return False


# Range ends as float32 can hold them, and whose difference float64 can (the grid's steps).
RANGE_END = Number(low=-EXTENT_LIMIT, high=EXTENT_LIMIT)

PARAMETRIC = Table(
    Parametric.kind,
    Parametric,
    (
        Field("x", Expression(), "x(u, v), object space: a formula in u, v, pi, e, numbers, "
              "+ - * / **, parentheses and sin cos tan asin acos atan atan2 sinh cosh tanh "
              "exp log sqrt abs min max pow; at most 2,000 characters and 64 levels of "
              "nesting", required=True, example="(3 + cos(2*pi*v)) * cos(2*pi*u)"),
        Field("y", Expression(), "y(u, v), as x", required=True, example="sin(2*pi*v)"),
        Field("z", Expression(), "z(u, v), as x", required=True,
              example="(3 + cos(2*pi*v)) * sin(2*pi*u)"),
        Field("u", Vector(2, RANGE_END, names="[from, to]"), "the range of u, each within "
              "+-1e30", attr="u_range"),
        Field("v", Vector(2, RANGE_END, names="[from, to]"), "the range of v, each within "
              "+-1e30", attr="v_range"),
        Field("resolution", Grid(1, 2048), "steps N of both u and v, or [nu, nv]; two "
              "triangles per grid cell", attr="grid"),
        Field("normals", Choice(PARAMETRIC_NORMALS), "derived: exact (differentiated "
              "formulas), N = r_u x r_v normalised, the limit normal at poles, outward on a "
              "closed surface; given: your `normal` formulas, normalised (a zero normal stays "
              "zero and is lit by the ambient terms only), drawn as they are; faceted: one "
              "normal per triangle; none: (0, 0, 1) everywhere"),
        Field("normal", Expression(3), "with normals: given, [nx, ny, nz]: three formulas in "
              "u and v, e.g. the exercise's r_u x r_v"),
    ),
    doc="A surface of your own: x, y and z as formulas in u and v. Seams where the surface "
    "closes on itself (u or v periodic, or the egg's (u, 1) = (1 - u, 0)) and collapsed "
    "rows (poles) are welded, so a closed surface is watertight and its back faces culled. "
    "The formulas are parsed, never run as code: a name, string, attribute or call outside "
    "the list is an error at its character.",
    check=_check_parametric,
)
