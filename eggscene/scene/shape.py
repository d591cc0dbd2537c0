"""What a node draws: a shape and the keys of each kind of shape (an object's `shape`)."""

from __future__ import annotations

from dataclasses import dataclass

from eggscene.scene.fields import (
    Checks,
    Choice,
    Expression,
    Field,
    Grid,
    Number,
    Table,
    Text,
    Vector,
)
from eggscene.scene.options import (
    MESH_FORMATS,
    MESH_NORMALS,
    NORMAL_MODES,
    PARAMETRIC_NORMALS,
    SHAPES,
)


@dataclass(frozen=True)
class Shape:
    """What a node draws: `kind` egg, teapot, parametric or mesh, `resolution`, `normals`,
    `size` (teapot), a parametric surface's formulas (sources, in u and v), parameter ranges,
    grid (nu, nv) and given normal formulas, and a mesh's `file` (resolved, absolute), the
    SHA-256 `digest` of its content, `fit` radius (None: as in the file) and the `vertices`
    its mesh has. Equal shapes share one mesh (the renderer's cache key), so everything here
    is hashable: strings and tuples; a changed file is a new digest, so a new shape."""

    kind: str
    resolution: int = 0
    normals: str = "analytic"
    size: float = 1.0
    x: str = ""
    y: str = ""
    z: str = ""
    u_range: tuple[float, float] = (0.0, 1.0)
    v_range: tuple[float, float] = (0.0, 1.0)
    grid: tuple[int, int] = (64, 64)
    normal: tuple[str, ...] = ()
    file: str = ""
    digest: str = ""
    fit: float | None = None
    vertices: int = 0

    def vertex_count(self) -> int:
        """The vertices building this shape gives, at most, computed from its fields alone (no
        numpy: `check` budgets meshes with it): exact for the egg; the teapot's 32 patches of
        R x R points before welding; a parametric grid's (nu + 1)(nv + 1) before welding;
        three per triangle when `faceted`; a mesh's as its file gave at load."""
        faceted = self.normals == "faceted"
        if self.kind == "egg":
            n = self.resolution
            return 3 * (2 * n * n - 4 * n) if faceted else n * n - 2 * n + 2
        if self.kind == "teapot":
            r = self.resolution
            return 3 * 64 * (r - 1) ** 2 if faceted else 32 * r * r
        if self.kind == "mesh":
            return self.vertices
        nu, nv = self.grid
        return 6 * nu * nv if faceted else (nu + 1) * (nv + 1)


# The largest scale, offset or size a node or shape may have, and 1 / the smallest scale: the
# GPU's matrices and vertices are float32 (largest 3.4e38), and beyond this a scene would
# reach inf or NaN there (a vertex of 1e39, the inverse of a scale of 1e-39).
EXTENT_LIMIT = 1e30

NORMALS = Field(
    "normals",
    Choice(NORMAL_MODES),
    "analytic: exact, outward, unit, finite everywhere, poles included; none: every vertex "
    "gets (0, 0, 1), as when glNormal is never called (the exercise's Fig. 3); faceted: one "
    "normal per triangle",
)


def _check_egg(c: Checks) -> None:
    """`resolution` must be even."""
    resolution = c.values["resolution"]
    if resolution % 2:
        c.error("resolution", f"{resolution} is odd",
                "the egg's resolution must be even so that its apex u = 1/2 is a grid line; "
                f"try {resolution + 1}")
        c.values["resolution"] = 64


EGG = Table(
    "egg",
    Shape,
    (
        Field("resolution", Number(low=4, high=2048, integer=True), "N, even: u and v are each "
              "divided into N equal steps, two triangles per grid cell", default=64),
        NORMALS,
    ),
    doc="The exercise's parametric egg, u, v in [0, 1], height 10 (y from 0 to 10). N is even "
    "so that the apex u = 1/2 is a grid line.",
    check=_check_egg,
)

TEAPOT = Table(
    "teapot",
    Shape,
    (
        Field("resolution", Number(low=2, high=256, integer=True),
              "points per Bezier patch edge, as freeglut's grid", default=8),
        Field("size", Number(low=0.0, high=EXTENT_LIMIT, low_open=True),
              "as glutSolidTeapot(size); at most 1e30, so that its float32 vertices stay "
              "finite"),
        NORMALS,
    ),
    doc="GLUT's solid teapot, as `glutSolidTeapot(size)` draws it.",
)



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
    from eggscene.config.expression import bounded, parse

    u, v = c.values["u_range"], c.values["v_range"]
    boxes = (tuple(sorted(u)), tuple(sorted(v)))
    sources = [s for k in keys for s in (c.values[k] if k == "normal" else (c.values[k],))]
    if all(bounded(parse(s), *boxes) for s in sources):
        return  # proven finite everywhere, without numpy (`check` imports none)
    from eggscene.geometry.parametric import nonfinite  # numpy; geometry imports the scene

    for key, message in nonfinite(c.values, keys):
        c.error(key, message,
                "keep the formula finite on the whole grid: change the range, or guard it "
                "(e.g. sqrt(abs(...)), max(..., 1e-9))")


PARAMETRIC = Table(
    "parametric",
    Shape,
    (
        Field("x", Expression(), "x(u, v), object space: a formula in u, v, pi, e, numbers, "
              "+ - * / **, parentheses and sin cos tan asin acos atan atan2 sinh cosh tanh "
              "exp log sqrt abs min max pow; at most 2,000 characters and 64 levels of "
              "nesting", required=True, example="(3 + cos(2*pi*v)) * cos(2*pi*u)"),
        Field("y", Expression(), "y(u, v), as x", required=True, example="sin(2*pi*v)"),
        Field("z", Expression(), "z(u, v), as x", required=True,
              example="(3 + cos(2*pi*v)) * sin(2*pi*u)"),
        Field("u", Vector(2), "the range of u, [from, to]", attr="u_range"),
        Field("v", Vector(2), "the range of v, [from, to]", attr="v_range"),
        Field("resolution", Grid(1, 2048), "steps N of both u and v, or [nu, nv]; two "
              "triangles per grid cell", attr="grid"),
        Field("normals", Choice(PARAMETRIC_NORMALS), "derived: exact (differentiated "
              "formulas), N = r_u x r_v normalised, the limit normal at poles, outward on a "
              "closed surface; given: your `normal` formulas, normalised (a zero normal stays "
              "zero and is lit by the ambient terms only), drawn as they are; faceted: one "
              "normal per triangle; none: (0, 0, 1) everywhere", default="derived"),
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

# A mesh file's limit: 64 MB is an OBJ of about a million vertices; the mesh built from it
# also counts against the scene's budget of vertices (eggscene.config.budget, 5 million).
MESH_FILE_BYTES = 64_000_000


def _check_mesh(c: Checks) -> None:
    """Read the file now (bounded, a regular file only), so that `check` reports a missing,
    unreadable or corrupt mesh at its `file`: the key becomes its resolved path and content
    hash, and the mesh is built and counted (numpy and trimesh are imported only here)."""
    written = c.values.get("file")
    if not written:
        return  # reported already
    path = (c.directory / written).resolve()
    c.values["file"] = str(path)
    from eggscene.config.files import Unreadable, read_regular

    suffix = path.suffix.lower().lstrip(".")
    if suffix not in MESH_FORMATS:
        c.error("file", f"unknown mesh format {'.' + suffix if suffix else '(no extension)'}",
                "the file name ends in " + ", ".join(f".{f}" for f in MESH_FORMATS))
        return
    try:
        raw = read_regular(path, MESH_FILE_BYTES, "mesh",
                           "decimate it (e.g. Blender's Decimate modifier) or export .glb")
    except Unreadable as error:
        hint = error.hint or "the path is relative to the scene file's folder"
        c.error("file", error.message, hint)
        return
    from eggscene.geometry.meshfile import MeshFileError, digest, load  # numpy, trimesh

    try:
        mesh, file_normals = load(path, raw, c.values["normals"], c.values.get("fit"))
    except MeshFileError as error:
        c.error("file", error.message, error.hint)
        return
    c.values["digest"], c.values["vertices"] = digest(raw), mesh.vertex_count
    if c.given("normals") and c.values["normals"] == "file" and not file_normals:
        c.warn("normals", "the file has no vertex normals; angle_weighted ones are drawn",
               "write normals: angle_weighted, area_weighted or faceted")


MESH = Table(
    "mesh",
    Shape,
    (
        Field("file", Text(), "the mesh file: " + ", ".join(f".{f}" for f in MESH_FORMATS)
              + ", relative to the scene file's folder; read when the scene loads (so "
              "`eggscene check` reports a missing or corrupt file), at most "
              f"{MESH_FILE_BYTES:,} bytes, its mesh within the scene's vertex budget; a "
              ".gltf's buffers must be embedded; needs trimesh (pip install "
              "'eggscene[mesh]')", required=True, example="bunny.obj"),
        Field("normals", Choice(MESH_NORMALS), "file: the file's vertex normals, normalised, "
              "where it has them (STL has none), else angle_weighted; angle_weighted: the "
              "faces' normals weighted by their angles at the vertex; area_weighted: by their "
              "areas; faceted: one normal per triangle. The computed ones weld vertices at "
              "equal positions first", default="file"),
        Field("fit", Number(low=0.0, high=EXTENT_LIMIT, low_open=True), "scale the mesh so "
              "that its farthest vertex is this far from the centre of its bounding box, "
              "which stays where it is (default: the file's size)", default=None,
              example=1.0),
    ),
    doc="A triangle mesh from a file, read through trimesh (the `mesh` extra). A file's scene "
    "(glTF nodes, OBJ objects) is one mesh, each part by its transform; nothing the file "
    "names (materials, external buffers) is opened. Back faces are culled only when trimesh "
    "finds the mesh watertight, consistently wound and facing out. Live reload watches the "
    "file too.",
    check=_check_mesh,
)

SHAPE_TABLES = {"egg": lambda: EGG, "teapot": lambda: TEAPOT, "parametric": lambda: PARAMETRIC,
                "mesh": lambda: MESH}
assert tuple(SHAPE_TABLES) == SHAPES
