"""The export's adapter to shapes and formulas: the only module of `eggscene.export` that knows
shape kinds, their fields and the formula trees (`eggscene.config.expression`), so that a
change to either is a change here alone.

`shape_code(shape)` says how a program draws a shape:

- `GridShape`: the exercise's loops over (u, v): positions from the formulas, normals from
  formulas (the egg's, or the user's `given` ones), or derived (r_u x r_v, the partial
  derivatives written out as code), each cell two triangles wound as eggscene winds them;
- `GlutTeapot`: `glutSolidTeapot(size)`, which draws eggscene's teapot triangles at freeglut's
  resolution 8 (measured: no interior pixel apart by more than 1 level of 255);
- `ArrayShape`: the mesh as arrays, for meshes from files and for teapots freeglut cannot
  draw (another resolution, other normals).

Formulas reach the writers as `Formula`, written out by `Formula.code(syntax)` with each
language's `Syntax`: the writers never see a tree.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from eggscene import expression as ex
from eggscene.scene import Shape

# Levels of binding, loosest first: a part is put in parentheses where its place needs more.
_SUM, _PROD, _NEG, _ATOM = 1, 2, 3, 4
# The largest difference between a loop's normal and eggscene's before that sample's normal is
# written out as a constant (poles, singular points): far below a level of 255.
NORMAL_TOLERANCE = 1e-6
GLUT_TEAPOT_RESOLUTION = 8  # freeglut's GLUT_SOLID_N_SUBDIV: what glutSolidTeapot draws


@dataclass(frozen=True)
class Syntax:
    """How one language writes a formula: its names of the functions (`functions`, by the
    formula's name) and templates for a power, a selection and a sign (`{0}`, `{1}`...)."""

    functions: Mapping[str, str]
    power: str
    select: str  # {0} <= {1} ? {2} : {3}
    sign: str  # {0}: -1, 0 or 1
    pi: str  # the name of pi


class Formula:
    """A formula in u and v, opaque to the writers: `code(syntax)` is its text."""

    def __init__(self, node: ex.Node) -> None:
        self._node = node

    def code(self, syntax: Syntax) -> str:
        return _code(self._node, syntax)[0]

    def values(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The formula on the grid, float64, as the program computes it (numpy's rules:
        inf and nan where the program's double arithmetic gives them)."""
        with np.errstate(all="ignore"):
            out = ex.evaluate(self._node, u, v)
        return np.broadcast_to(np.asarray(out, dtype=np.float64), np.broadcast_shapes(
            np.shape(u), np.shape(v)))  # fmt: skip


def formula(source: str) -> Formula:
    return Formula(ex.parse(source))


def number(x: float) -> str:
    """A float literal that C and Python read alike (always with a point or an exponent, so
    that C never divides integers)."""
    text = repr(float(x))
    return text if any(c in text for c in ".en") else text + ".0"


def _code(node: ex.Node, s: Syntax) -> tuple[str, int]:  # noqa: C901
    """(text, binding level) of `node`; each part evaluated in eggscene's order."""
    op = node.op
    if op == "num":
        if node.value == math.pi:  # folded from the formula's `pi`: written as a name again
            return s.pi, _ATOM
        text = number(node.value)
        return text, _NEG if text.startswith("-") else _ATOM
    if op == "var":
        return node.name, _ATOM
    if op == "neg":
        inner, level = _code(node.args[0], s)
        return "-" + (inner if level == _ATOM else f"({inner})"), _NEG
    if op == "sum":
        parts = []
        for k, (arg, sign) in enumerate(zip(node.args, node.signs, strict=True)):
            text, level = _code(arg, s)
            if k == 0:  # the first term keeps its place: a + b + c is (a + b) + c
                text = text if sign == 1 and level >= _SUM else f"({text})"
                parts.append(text if sign == 1 else f"-{text}")
            else:
                parts.append(("+ " if sign == 1 else "- ")
                             + (text if level > _SUM and level != _NEG else f"({text})"))
        return " ".join(parts), _SUM
    if op == "prod":  # eggscene multiplies the factors first, then divides by each in turn
        top = [a for a, p in zip(node.args, node.signs, strict=True) if p == 1]
        bottom = [a for a, p in zip(node.args, node.signs, strict=True) if p == -1]
        parts = []
        for k, arg in enumerate(top):
            text, level = _code(arg, s)
            ok = level >= _PROD if k == 0 else level == _ATOM
            parts.append(text if ok else f"({text})")
        text = " * ".join(parts) if parts else "1.0"
        for arg in bottom:
            inner, level = _code(arg, s)
            text += " / " + (inner if level == _ATOM else f"({inner})")
        return text, _PROD
    if op == "pow" and node.args[1].is_const and node.args[1].value == 1.0:
        return _code(node.args[0], s)  # u ** 1, as a derivative leaves it: u itself
    args = [_code(a, s)[0] for a in node.args]
    if op == "pow":
        return s.power.format(*args), _ATOM
    if op == "select":
        return s.select.format(*args), _ATOM
    if op == "sign":
        return s.sign.format(*args), _ATOM
    return f"{s.functions.get(op, op)}({', '.join(args)})", _ATOM


# --- how each kind of shape is drawn -------------------------------------------------------


@dataclass(frozen=True)
class NormalFix:
    """Normals the loops cannot compute from the formulas, given as constants: a whole row i
    (a pole, where the grid row collapses to one point), a column j, or one sample."""

    rows: tuple[tuple[int, tuple[float, float, float]], ...] = ()
    columns: tuple[tuple[int, tuple[float, float, float]], ...] = ()
    points: tuple[tuple[int, int, tuple[float, float, float]], ...] = ()

    def __bool__(self) -> bool:
        return bool(self.rows or self.columns or self.points)


@dataclass(frozen=True)
class GridShape:
    """A surface drawn by the exercise's loops: u = u0 + (u1 - u0) i / nu, v likewise.

    position : x, y, z in u and v
    normal : "formula" (`normal_formulas` are nx, ny, nz, normalised; zero stays zero),
        "derived" (`normal_formulas` are x_u, y_u, z_u, x_v, y_v, z_v: N = r_u x r_v, times
        the cell's orientation, normalised), "faceted" (each triangle's own normal) or
        "none" (glNormal3f(0, 0, 1))
    reversed_cells : rectangles [i0, i1) x [j0, j1) of cells wound the other way round (and
        whose derived normals are flipped): where r_u x r_v points inward
    fix : normals given as constants (see `NormalFix`)
    comment : why the formulas are as they are, for the program's comment
    """

    kind: str
    nu: int
    nv: int
    u_range: tuple[float, float]
    v_range: tuple[float, float]
    position: tuple[Formula, Formula, Formula]
    normal: str
    normal_formulas: tuple[Formula, ...] = ()
    reversed_cells: tuple[tuple[int, int, int, int], ...] = ()
    fix: NormalFix = field(default_factory=NormalFix)
    comment: str = ""


@dataclass(frozen=True)
class GlutTeapot:
    size: float
    comment: str


@dataclass(frozen=True, eq=False)
class ArrayShape:
    """A mesh as arrays: positions and normals (V, 3) float32, triangles (T, 3) uint32,
    counter-clockwise seen from outside."""

    positions: np.ndarray
    normals: np.ndarray
    triangles: np.ndarray
    comment: str


ShapeCode = GridShape | GlutTeapot | ArrayShape

# The exercise's egg. Positions as the exercise writes them; normals from the factored form of
# r_u x r_v (`eggscene.geometry.egg`), because the exercise's own cross product is zero at the
# poles and points inward on u > 1/2.
_EGG_F = "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)"
EGG_POSITION = (f"{_EGG_F} * cos(pi*v)", "160*u**4 - 320*u**3 + 160*u**2",
                f"{_EGG_F} * sin(pi*v)")  # fmt: skip
_EGG_A = "512*(u*(1 - u))*(2*u - 1)"  # -8/5 g'(u): zero only at the poles
_EGG_B = "9*(3 - (2*u - 1)**2*(6 + 5*(2*u - 1)**2))"  # 8/5 f'(u): -72 or 27 at the poles
EGG_NORMAL = (f"{_EGG_A} * cos(pi*v)", _EGG_B, f"{_EGG_A} * sin(pi*v)")
EGG_COMMENT = (
    "The exercise's egg: x, y, z as the exercise writes them. Its normal r_u x r_v =\n"
    "pi f(u) (g'(u) cos(pi v), -f'(u), g'(u) sin(pi v)) has the factor pi f(u), which is zero\n"
    "at the poles (u = 0, 1/2, 1) and negative on u < 1/2; dividing it out and turning the\n"
    "bracket outward (times -8/5) leaves N ~ (A cos(pi v), B, A sin(pi v)) with\n"
    "A = 512 u (1 - u) (2u - 1) and B = 9 (3 - 6 s^2 - 5 s^4), s = 2u - 1: finite, nonzero and\n"
    "outward everywhere, poles included. Cells on u >= 1/2 are wound the other way round, so\n"
    "that every triangle is counter-clockwise seen from outside."
)


def shape_code(shape: Shape) -> ShapeCode:
    """How a program draws `shape` (see the module docstring)."""
    if shape.kind == "egg":
        return _egg(shape)
    if shape.kind == "parametric":
        return _parametric(shape)
    if shape.kind == "teapot" and shape.resolution == GLUT_TEAPOT_RESOLUTION and (
            shape.normals == "analytic"):  # fmt: skip
        return GlutTeapot(shape.size, "glutSolidTeapot draws eggscene's teapot at freeglut's "
                          "resolution 8 (measured: every interior pixel within 1 level)")
    return _arrays(shape)


def describe(shape: Shape) -> str:
    """The shape's keys for a comment: `egg, resolution 128, normals analytic`."""
    if shape.kind == "egg":
        return f"egg, resolution {shape.resolution}, normals {shape.normals}"
    if shape.kind == "teapot":
        return (f"teapot, size {shape.size:g}, resolution {shape.resolution}, "
                f"normals {shape.normals}")  # fmt: skip
    if shape.kind == "parametric":
        nu, nv = shape.grid
        return f"parametric, resolution [{nu}, {nv}], normals {shape.normals}"
    if shape.kind == "mesh":
        return f"mesh from {shape.file}, normals {shape.normals}"
    # any other kind: its own keys, as the scene file gives them
    keys = ", ".join(f"{f.name} {getattr(shape, f.name)}" for f in dataclasses.fields(shape))
    return f"{shape.kind}, {keys}"


def _egg(shape: Shape) -> GridShape:
    n = shape.resolution
    position = tuple(formula(s) for s in EGG_POSITION)
    normal = shape.normals if shape.normals in ("none", "faceted") else "formula"
    return GridShape("egg", n, n, (0.0, 1.0), (0.0, 1.0), position, normal,  # type: ignore[arg-type]
                     tuple(formula(s) for s in EGG_NORMAL) if normal == "formula" else (),
                     reversed_cells=((n // 2, n, 0, n),), comment=EGG_COMMENT)  # fmt: skip


def _parametric(shape: Shape) -> GridShape:
    from eggscene.geometry import parametric

    surface = parametric.of(shape)
    g = parametric.grid(shape)
    nu, nv = shape.grid
    cell_flip = g.flip[:nu, :nv]  # each cell's orientation (its band's)
    reversed_cells = _rectangles(cell_flip < 0)
    position = tuple(Formula(t) for t in surface.r)
    mode = shape.normals
    comment = ""
    if mode == "given":
        normal, formulas = "formula", tuple(Formula(t) for t in surface.normal)
        comment = "Normals: your `normal` formulas, normalised (a zero normal stays zero)."
    elif mode == "derived":
        normal = "derived"
        formulas = tuple(Formula(t) for t in (*surface.r_u, *surface.r_v))
        comment = ("Normals: N = r_u x r_v from the partial derivatives of x, y and z, "
                   "differentiated exactly at export, normalised.")  # fmt: skip
    else:
        normal, formulas = mode, ()
    if reversed_cells:
        comment += ("\nr_u x r_v points inward on some cells (a band between poles, or the "
                    "whole surface as parametrised): those are wound the other way round and "
                    "their derived normals flipped, so that all face out.")  # fmt: skip
    code = GridShape("parametric", nu, nv, shape.u_range, shape.v_range, position, normal,  # type: ignore[arg-type]
                     formulas, reversed_cells, comment=comment.strip())  # fmt: skip
    if normal not in ("formula", "derived"):
        return code
    from eggscene import geometry

    mesh = geometry.build(shape, np.float64)
    wanted = mesh.normals[g.vertex]  # (nu + 1, nv + 1, 3): eggscene's normal of each sample
    fix = _fixes(loop_normals(code, g.u, g.v), wanted)
    if fix:
        code = _with_fix(code, fix)
    return code


def _with_fix(code: GridShape, fix: NormalFix) -> GridShape:
    import dataclasses

    why = ("Where r_u x r_v vanishes (a pole, where a grid row or column collapses to one "
           "point) the loops cannot normalise it: there eggscene's normal, the limit along "
           "the row (r_u x r_uv), computed at export, is given as a constant.")
    return dataclasses.replace(code, fix=fix, comment=(code.comment + "\n" + why).strip())


def loop_normals(code: GridShape, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(nu + 1, nv + 1, 3) float64: the normals the program's loops compute before the
    `fix` (what `_fixes` checks against eggscene's); nan where they are not finite."""
    uu, vv = u[:, None], v[None, :]
    f = [x.values(uu, vv) for x in code.normal_formulas]
    if code.normal == "derived":
        r_u, r_v = np.stack(f[:3], -1), np.stack(f[3:], -1)
        n = np.cross(r_u, r_v) * cell_signs(code)[:, :, None]
    else:
        n = np.stack(f, -1)
    with np.errstate(all="ignore"):
        length = np.linalg.norm(n, axis=-1, keepdims=True)
        return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)


def cell_signs(code: GridShape) -> np.ndarray:
    """(nu + 1, nv + 1) +-1: the orientation the loops give each sample (its cell's; the
    last row and column take the cells before them)."""
    sign = np.ones((code.nu, code.nv))
    for i0, i1, j0, j1 in code.reversed_cells:
        sign[i0:i1, j0:j1] = -1
    return np.pad(sign, ((0, 1), (0, 1)), mode="edge")


def _fixes(computed: np.ndarray, wanted: np.ndarray) -> NormalFix:
    """The samples whose computed normal is not eggscene's, as whole rows, whole columns
    (each one normal) and single points."""
    bad = ~(np.abs(computed - wanted) <= NORMAL_TOLERANCE).all(axis=-1)

    def one(values: np.ndarray) -> tuple[float, float, float] | None:
        first = values[0]
        same = np.allclose(values, first, atol=1e-12)
        return tuple(float(c) + 0.0 for c in first) if same else None  # + 0.0: no -0.0

    rows, columns = [], []
    for i in np.flatnonzero(bad.all(axis=1)):
        n = one(wanted[i])
        if n is not None:
            rows.append((int(i), n))
            bad[i] = False
    for j in np.flatnonzero(bad.all(axis=0) & bad.any(axis=0)):
        n = one(wanted[:, j])
        if n is not None:
            columns.append((int(j), n))
            bad[:, j] = False
    points = [(int(i), int(j), tuple(float(c) + 0.0 for c in wanted[i, j]))
              for i, j in zip(*np.nonzero(bad), strict=True)]  # fmt: skip
    return NormalFix(tuple(rows), tuple(columns), tuple(points))  # type: ignore[arg-type]


def _rectangles(mask: np.ndarray) -> tuple[tuple[int, int, int, int], ...]:
    """`mask` (nu, nv) bool as rectangles [i0, i1) x [j0, j1): runs of equal rows, and in
    each the runs of True columns."""
    out = []
    i = 0
    while i < len(mask):
        k = i
        while k + 1 < len(mask) and np.array_equal(mask[k + 1], mask[i]):
            k += 1
        row = np.r_[False, mask[i], False]
        starts = np.flatnonzero(row[1:] & ~row[:-1])
        ends = np.flatnonzero(~row[1:] & row[:-1])
        out += [(i, k + 1, int(a), int(b)) for a, b in zip(starts, ends, strict=True)]
        i = k + 1
    return tuple(out)


def _arrays(shape: Shape) -> ArrayShape:
    from eggscene import geometry

    mesh = geometry.build(shape, np.float32)
    if shape.kind == "teapot":
        why = (f"glutSolidTeapot always draws freeglut's resolution {GLUT_TEAPOT_RESOLUTION} "
               "with its own normals; this teapot's resolution or normals differ, so its "
               "triangles are given as arrays, as eggscene builds them")  # fmt: skip
    else:
        why = "the mesh as eggscene builds it from the file, as arrays"
    return ArrayShape(np.ascontiguousarray(mesh.positions, np.float32),
                      np.ascontiguousarray(mesh.normals, np.float32),
                      np.ascontiguousarray(mesh.triangles, np.uint32), why)  # fmt: skip


def input_files(shape: Shape) -> tuple[str, ...]:
    """The files `shape` was read from (a mesh's), which the export must not overwrite."""
    return (shape.file,) if shape.kind == "mesh" and shape.file else ()
