"""`shape: parametric`: a surface of the user's own formulas in u and v
(`eggscene.geometry.parametric`, the formulas read by `eggscene.expression`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from eggscene.expression import bounded, parse
from eggscene.options import PARAMETRIC_NORMALS
from eggscene.scene.fields import Checks, Choice, Expression, Field, Grid, Table, Vector
from eggscene.scene.shape import Shape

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


def _check_parametric(c: Checks) -> None:
    """`normal` goes with `normals: given` (and it needs one); each parameter range has
    two different ends; `x`, `y`, `z` (and a given `normal`) are finite at every grid point."""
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
    u, v = c.values["u_range"], c.values["v_range"]
    boxes = (tuple(sorted(u)), tuple(sorted(v)))
    sources = [s for k in keys for s in (c.values[k] if k == "normal" else (c.values[k],))]
    if all(bounded(parse(s), *boxes) for s in sources):
        return  # proven finite everywhere, without numpy (`check` imports none)
    from eggscene.geometry.parametric import nonfinite  # numpy

    for key, message in nonfinite(c.values, keys):
        c.error(key, message,
                "keep the formula finite on the whole grid: change the range, or guard it "
                "(e.g. sqrt(abs(...)), max(..., 1e-9))")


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
        Field("u", Vector(2, names="[from, to]"), "the range of u", attr="u_range"),
        Field("v", Vector(2, names="[from, to]"), "the range of v", attr="v_range"),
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
