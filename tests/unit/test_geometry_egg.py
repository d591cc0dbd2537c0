"""The egg: positions and normals against a 50-digit reference, and the welded mesh.

The reference is the exercise's own formula, evaluated with mpmath in the expanded form the
exercise prints: r(u, v) and the normal r_u x r_v, normalised and turned outward.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import numpy.polynomial.polynomial as P
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eggscene.geometry import egg
from eggscene.geometry.mesh import Mesh

DTYPES = (np.float64, np.float32)
POLES = (0.0, 0.5, 1.0)
POLE_NORMALS = {0.0: (0.0, -1.0, 0.0), 0.5: (0.0, 1.0, 0.0), 1.0: (0.0, -1.0, 0.0)}
ANGLE_ULPS = 4  # the normal's direction to within this many ulps of 1 radian
POSITION_ULPS = 8  # each position component to within this many ulps of its exact value

# The exercise's polynomials, lowest power first.
F = np.array([0, -45, 180, -270, 225, -90], dtype=float)
G = np.array([0, 0, 160, -320, 160], dtype=float)


# -- the 50-digit reference ------------------------------------------------------------------


def _exact(u: float, v: float) -> tuple[list, list | None]:
    """(position, outward unit normal) at the float values u, v, or normal None where the
    exercise's cross product is exactly zero."""
    with mpmath.workdps(50):
        u, v = mpmath.mpf(float(u)), mpmath.mpf(float(v))
        f, g = mpmath.polyval(F.tolist(), u, asc=True), mpmath.polyval(G.tolist(), u, asc=True)
        df = mpmath.polyval(P.polyder(F).tolist(), u, asc=True)
        dg = mpmath.polyval(P.polyder(G).tolist(), u, asc=True)
        c, s = mpmath.cospi(v), mpmath.sinpi(v)
        r = [f * c, g, f * s]
        r_u = [df * c, dg, df * s]
        r_v = [-mpmath.pi * f * s, mpmath.mpf(0), mpmath.pi * f * c]
        n = _cross(r_u, r_v)
        length = mpmath.sqrt(sum(x * x for x in n))
        if length == 0:
            return r, None
        if n[0] * r[0] + n[2] * r[2] < 0:  # outward: away from the axis of the slice
            n = [-x for x in n]
        return r, [x / length for x in n]


def _exact_normal(u: float, v: float) -> list:
    n = _exact(u, v)[1]
    if n is None:  # only at the poles, where the normal is the limit
        assert float(u) in POLES
        return [mpmath.mpf(x) for x in POLE_NORMALS[float(u)]]
    return n


def _cross(a: list, b: list) -> list:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _angle(a: np.ndarray, b: list) -> float:
    """Angle in radians between the float vector a and the mpmath vector b, robust near 0."""
    with mpmath.workdps(50):
        a = [mpmath.mpf(float(x)) for x in a]
        dot = sum(x * y for x, y in zip(a, b, strict=True))
        return float(mpmath.atan2(mpmath.norm(_cross(a, b)), dot))


def _angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(...) float64 angles between the rows of a and b, robust near 0."""
    a, b = a.astype(np.float64), b.astype(np.float64)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


# -- parameter sets --------------------------------------------------------------------------


def _near_poles(dtype: type) -> np.ndarray:
    """u at the poles, 10^-k away from them (k = 1..15) and their float neighbours."""
    us = []
    for pole in POLES:
        us.append(pole)
        us += [pole + side * 10.0**-k for k in range(1, 16) for side in (-1, 1)]
        here = dtype(pole)
        us += [np.nextafter(here, dtype(-1)), np.nextafter(here, dtype(2))]
    us = np.array(us, dtype=np.float64).astype(dtype)
    return np.unique(us[(us >= 0) & (us <= 1)])


def _sample(dtype: type) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) of dtype: random points, the pole neighbourhoods and the seam, both halves."""
    rng = np.random.default_rng(3)
    near = _near_poles(dtype)
    v_near = np.array([0, 0.25, 0.5, 0.9, 1.0])
    u_seam = np.concatenate([rng.random(20) / 2, 0.5 + rng.random(20) / 2])
    u = np.concatenate([rng.random(300), np.repeat(near, v_near.size), np.tile(u_seam, 2)])
    v = np.concatenate([rng.random(300), np.tile(v_near, near.size), np.repeat([0.0, 1.0], 40)])
    return u.astype(dtype), v.astype(dtype)


# -- the closed forms the module relies on ---------------------------------------------------


def test_factored_forms_are_the_exercise_polynomials():
    # exact: small integer coefficients
    u = np.array([0.0, 1.0])
    m = P.polymul(u, [1.0, -1.0])  # u (1 - u)
    s = np.array([-1.0, 2.0])  # 2u - 1
    q = P.polymul(s, s)
    np.testing.assert_array_equal(P.polymul(P.polymul(45 * m, s), P.polysub([1.0], m)), F)
    np.testing.assert_array_equal(160 * P.polymul(m, m), G)
    # the normal's components: 8/5 f' = 9 (3 - 6q - 5q^2) and -8/5 g' = 512 m s
    axial = 9 * P.polysub([3.0], P.polyadd(6 * q, 5 * P.polymul(q, q)))
    np.testing.assert_array_equal(8 * P.polyder(F), 5 * axial)
    np.testing.assert_array_equal(-8 * P.polyder(G), 5 * 512 * P.polymul(m, s))


# -- positions and normals against the reference ---------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_normals_match_the_exercise_formula_to_a_few_ulps(dtype):
    u, v = _sample(dtype)
    n = egg.normal(u, v, dtype=dtype)
    assert n.dtype == dtype and n.shape == u.shape + (3,)
    worst = max(_angle(n[i], _exact_normal(u[i], v[i])) for i in range(u.size))
    assert worst <= ANGLE_ULPS * np.finfo(dtype).eps


@pytest.mark.parametrize("dtype", DTYPES)
def test_positions_match_the_exercise_formula_relative_to_each_value(dtype):
    u, v = _sample(dtype)
    p = egg.position(u, v, dtype=dtype)
    assert p.dtype == dtype and p.shape == u.shape + (3,)
    eps, tiny = np.finfo(dtype).eps, np.finfo(dtype).smallest_normal
    for i in range(u.size):
        exact = _exact(u[i], v[i])[0]
        for c in range(3):
            error = abs(float(mpmath.mpf(float(p[i, c])) - exact[c]))
            # relative to the value itself, so the roots keep their digits too; the floor
            # only admits results that underflow (float32 u = 1e-45)
            assert error <= POSITION_ULPS * eps * abs(float(exact[c])) + tiny, (u[i], v[i], c)


@pytest.mark.parametrize("dtype", DTYPES)
def test_poles_are_exact(dtype):
    v = np.array([0.0, 0.25, 0.5, 0.7, 1.0], dtype=dtype)
    for pole, expected in POLE_NORMALS.items():
        n = egg.normal(dtype(pole), v, dtype=dtype)
        np.testing.assert_array_equal(n, np.broadcast_to(expected, n.shape))
        p = egg.position(dtype(pole), v, dtype=dtype)
        apex = egg.HEIGHT if pole == 0.5 else 0.0
        np.testing.assert_array_equal(p, np.broadcast_to((0.0, apex, 0.0), p.shape))


@pytest.mark.parametrize("dtype", DTYPES)
def test_near_the_poles_the_normal_points_down_at_the_bottom_and_up_at_the_apex(dtype):
    u = _near_poles(dtype)
    n = egg.normal(u[:, None], np.linspace(0, 1, 9, dtype=dtype), dtype=dtype)
    top = np.abs(u - 0.5) < 0.2  # 0.5 +- 0.1 and closer; the others are 0.1 or less from 0, 1
    assert (n[top, :, 1] > 0).all()
    assert (n[~top, :, 1] < 0).all()


def test_seam_edges_are_exactly_zero_where_sin_pi_v_is():
    # sin(pi v) must vanish exactly at v = 0 and 1 for the seam to close
    for dtype in DTYPES:
        u = np.linspace(0, 1, 11, dtype=dtype)
        for v in (0.0, 1.0):
            assert (egg.position(u, v, dtype)[:, 2] == 0).all()
            assert (egg.normal(u, v, dtype)[:, 2] == 0).all()
        assert (egg.position(u, 0.5, dtype)[:, 0] == 0).all()


def test_broadcasting_and_scalars():
    u = np.linspace(0, 1, 5)[:, None, None]
    v = np.linspace(0, 1, 7)[None, :, None]
    assert egg.position(u, v).shape == (5, 7, 1, 3)
    assert egg.normal(u, v).shape == (5, 7, 1, 3)
    assert egg.position(0.25, 0.3).shape == (3,)
    np.testing.assert_array_equal(egg.normal(u, v)[2, 3, 0], egg.normal(u[2, 0, 0], v[0, 3, 0]))


def test_float32_is_computed_in_float32():
    rng = np.random.default_rng(5)
    u, v = rng.random(2000).astype(np.float32), rng.random(2000).astype(np.float32)
    for f in (egg.position, egg.normal):
        single = f(u, v, dtype=np.float32)
        double = f(u, v, dtype=np.float64)
        assert single.dtype == np.float32
        # a float64 computation cast at the end would match the rounded float64 result
        # everywhere; float32 arithmetic differs from it in the last bits here and there
        assert (single != double.astype(np.float32)).any()


def test_unsupported_dtype_is_rejected():
    with pytest.raises(ValueError, match="float32 or float64"):
        egg.normal(0.3, 0.3, dtype=np.int32)


# -- finite differences ----------------------------------------------------------------------

# bounds on the third derivatives over [0, 1]^2, for the central differences' truncation error
R_UUU = math.hypot(1620, 1920)  # |f'''| <= 1620, |g'''| <= 1920
R_VVV = math.pi**3 * 45 / 4  # pi^3 |f|, |f| = 45 m |s| (1 - m) <= 45/4


def test_normal_is_perpendicular_to_central_differences_and_along_their_cross_product():
    rng = np.random.default_rng(7)
    u = np.concatenate([0.02 + 0.46 * rng.random(200), 0.52 + 0.46 * rng.random(200)])
    v = rng.random(400)
    h = 1e-5
    d_u = (egg.position(u + h, v) - egg.position(u - h, v)) / (2 * h)
    d_v = (egg.position(u, v + h) - egg.position(u, v - h)) / (2 * h)
    # truncation h^2 r'''/6, plus two positions' rounding (|r| <= 10 per component) over 2h
    rounding = POSITION_ULPS * np.finfo(float).eps * egg.HEIGHT * math.sqrt(3) / h
    tol_u, tol_v = h**2 * R_UUU / 6 + rounding, h**2 * R_VVV / 6 + rounding
    n = egg.normal(u, v)
    assert (np.abs(np.sum(n * d_u, axis=-1)) <= tol_u).all()
    assert (np.abs(np.sum(n * d_v, axis=-1)) <= tol_v).all()
    # r_u x r_v is the exercise's normal: outward on u < 1/2, inward on u > 1/2
    raw = np.cross(d_u, d_v) * np.where(u < 0.5, 1, -1)[:, None]
    # r_u and r_v are perpendicular, so each difference's error turns the normal by at most
    # its error over its length
    bound = 2 * (tol_u / np.linalg.norm(d_u, axis=-1) + tol_v / np.linalg.norm(d_v, axis=-1))
    assert (_angles(raw, n) <= bound).all()


# -- properties on random (u, v) -------------------------------------------------------------

# Uniform floats rarely land within 1e-12 of a pole, so the stiff places are drawn on purpose:
# the poles themselves, 10^-k from them and their float32 and float64 neighbours, and floats
# within a few ulps of those.
_stiff = sorted({float(u) for dtype in (np.float32, np.float64) for u in _near_poles(dtype)})
unit = (
    st.floats(0, 1, allow_nan=False, allow_infinity=False)
    | st.sampled_from(_stiff)
    | st.builds(
        lambda u, steps: float(min(max(u + steps * np.spacing(u if u else 1e-300), 0.0), 1.0)),
        st.sampled_from(_stiff),
        st.integers(-4, 4),
    )
)


@settings(max_examples=300, deadline=None)
@given(u=unit, v=unit)
def test_normal_is_finite_unit_and_outward(u, v):
    for dtype in DTYPES:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            n = egg.normal(u, v, dtype=dtype)
            p = egg.position(u, v, dtype=dtype)
        assert np.isfinite(n).all() and np.isfinite(p).all()
        assert abs(np.linalg.norm(n.astype(np.float64)) - 1) <= 2 * np.finfo(dtype).eps
        c, s = math.cos(math.pi * float(dtype(v))), math.sin(math.pi * float(dtype(v)))
        # signed distance from the axis and the normal's outward part, compared by sign
        # because their product underflows next to the poles
        out_p, out_n = p[0] * c + p[2] * s, n[0] * c + n[2] * s
        if out_p != 0:
            assert np.sign(out_n) == np.sign(out_p)
        # the widest slice is at |u - 1/2| = sqrt((2 sqrt(6) - 3) / 5) / 2 = 0.308...
        if abs(float(dtype(u)) - 0.5) > 0.31:
            assert n[1] < 0
        elif abs(float(dtype(u)) - 0.5) < 0.3:
            assert n[1] > 0


@settings(max_examples=300, deadline=None)
@given(u=unit, v=unit)
def test_normal_points_away_from_the_centre_of_its_slice(u, v):
    u = min(max(u, 1e-3), 1 - 1e-3)
    if abs(u - 0.5) < 1e-3:
        u = 0.5 + 1e-3
    p, n = egg.position(u, v), egg.normal(u, v)
    assert np.dot(n, p - (0.0, p[1], 0.0)) > 0


@settings(max_examples=300, deadline=None)
@given(u=unit, v=unit)
def test_float32_agrees_with_float64(u, v):
    u32, v32 = np.float32(u), np.float32(v)
    n32, n64 = egg.normal(u32, v32, np.float32), egg.normal(u32, v32, np.float64)
    assert _angles(n32, n64) <= ANGLE_ULPS * np.finfo(np.float32).eps
    p32, p64 = egg.position(u32, v32, np.float32), egg.position(u32, v32, np.float64)
    eps, tiny = np.finfo(np.float32).eps, np.finfo(np.float32).smallest_normal
    assert (np.abs(p32 - p64) <= POSITION_ULPS * eps * np.abs(p64) + tiny).all()


@settings(max_examples=300, deadline=None)
@given(u=unit)
def test_the_v1_edge_of_one_half_is_the_v0_edge_of_the_other(u):
    eps = np.finfo(float).eps
    np.testing.assert_allclose(egg.position(u, 1), egg.position(1 - u, 0), rtol=0, atol=64 * eps)
    assert _angles(egg.normal(u, 1), egg.normal(1 - u, 0)) <= 64 * eps


# -- the mesh --------------------------------------------------------------------------------


def _directed_edges(mesh: Mesh) -> np.ndarray:
    t = mesh.triangles.astype(np.int64)
    return np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])


def _check_closed(mesh: Mesh) -> None:
    """Watertight and consistently oriented: each directed edge once, and its reverse too."""
    edges = _directed_edges(mesh)
    v = mesh.vertex_count
    keys = edges[:, 0] * v + edges[:, 1]
    assert np.unique(keys).size == keys.size
    assert np.isin(edges[:, 1] * v + edges[:, 0], keys).all()
    assert v - keys.size // 2 + mesh.triangle_count == 2  # Euler characteristic of a sphere


def _check_faces(mesh: Mesh) -> None:
    """No degenerate triangles, no duplicate vertices, winding along the vertex normals."""
    t = mesh.triangles
    assert ((t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0])).all()
    p = mesh.positions.astype(np.float64)
    area2 = np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1)
    assert (area2 > 0).all()
    assert np.unique(mesh.positions, axis=0).shape[0] == mesh.vertex_count
    faces = mesh.face_normals()
    for corner in range(3):
        assert (np.sum(faces * mesh.normals[t[:, corner]], axis=1) > 0).all()


def _volume(mesh: Mesh) -> float:
    p = mesh.positions.astype(np.float64)[mesh.triangles]
    return float(np.sum(np.linalg.det(p)) / 6)


def _exact_volume() -> float:
    """pi f^2 dg over the lower half, u in [0, 1/2], where y rises from 0 to 10."""
    integral = P.polyint(P.polymul(P.polymul(F, F), P.polyder(G)))
    return math.pi * float(P.polyval(0.5, integral) - P.polyval(0.0, integral))


@pytest.mark.parametrize("n", [4, 6, 8, 10, 16])
@pytest.mark.parametrize("dtype", DTYPES)
def test_mesh_is_a_closed_welded_egg(n, dtype):
    mesh = egg.mesh(n, dtype=dtype)
    assert mesh.vertex_count == n * n - 2 * n + 2  # (N + 1)^2 samples, poles and seam welded
    assert mesh.triangle_count == 2 * n * n - 4 * n  # pole cells give one triangle, not two
    assert mesh.positions.dtype == dtype and mesh.normals.dtype == dtype
    assert mesh.triangles.dtype == np.uint32
    assert mesh.positions.shape == mesh.normals.shape == (mesh.vertex_count, 3)
    assert mesh.triangles.min() == 0 and mesh.triangles.max() == mesh.vertex_count - 1
    _check_closed(mesh)
    _check_faces(mesh)
    assert _volume(mesh) > 0  # counter-clockwise outside encloses positive volume


@pytest.mark.parametrize("dtype", DTYPES)
def test_mesh_vertices_are_the_grid_samples_and_cover_the_seam(dtype):
    n = 8
    mesh = egg.mesh(n, dtype=dtype)
    steps = np.arange(n + 1, dtype=dtype) / dtype(n)
    grid_p = egg.position(steps[:, None], steps[None, :], dtype).reshape(-1, 3)
    grid_n = egg.normal(steps[:, None], steps[None, :], dtype).reshape(-1, 3)
    distance = np.linalg.norm(
        mesh.positions[:, None].astype(np.float64) - grid_p[None].astype(np.float64), axis=2
    )
    # every vertex is exactly a sample, with the sample's analytic normal
    exact = distance == 0
    assert exact.any(axis=1).all()
    first = exact.argmax(axis=1)
    np.testing.assert_array_equal(mesh.normals, grid_n[first])
    # every sample, the seam column v = 1 included, is a vertex up to rounding: no cracks
    assert (distance.min(axis=0) <= 64 * np.finfo(dtype).eps * egg.HEIGHT).all()


def test_mesh_at_256_is_closed_oriented_and_close_to_the_egg():
    n = 256
    mesh = egg.mesh(n)
    assert (mesh.vertex_count, mesh.triangle_count) == (n * n - 2 * n + 2, 2 * n * n - 4 * n)
    _check_closed(mesh)
    _check_faces(mesh)
    normal_length = np.linalg.norm(mesh.normals.astype(np.float64), axis=1)
    assert np.abs(normal_length - 1).max() <= 2 * np.finfo(np.float32).eps
    # inscribed polyhedron: the volume converges like 1/N^2 from below
    exact = _exact_volume()
    assert 0 < exact - _volume(mesh) < 100 / n**2 * exact
    # faces follow the surface: a face turns from its vertices' normals by O(1/N)
    t = mesh.triangles
    faces = mesh.face_normals()
    worst = max(_angles(faces, mesh.normals[t[:, c]]).max() for c in range(3))
    assert worst < 10 / n


def test_normal_modes():
    analytic = egg.mesh(8)
    none = egg.mesh(8, normals="none")
    np.testing.assert_array_equal(none.positions, analytic.positions)
    np.testing.assert_array_equal(none.triangles, analytic.triangles)
    np.testing.assert_array_equal(none.normals, np.broadcast_to((0, 0, 1), none.normals.shape))
    faceted = egg.mesh(8, normals="faceted", dtype=np.float64)
    assert faceted.vertex_count == 3 * analytic.triangle_count
    assert faceted.normals.dtype == np.float64
    np.testing.assert_allclose(faceted.normals, np.repeat(faceted.face_normals(), 3, axis=0))
    welded = egg.mesh(8, dtype=np.float64)
    np.testing.assert_array_equal(faceted.positions, welded.positions[welded.triangles.ravel()])
    with pytest.raises(ValueError, match="normals"):
        egg.mesh(8, normals="smooth")


@pytest.mark.parametrize("resolution", [0, 2, 3, 5, 63, -4, 2049, 2050, 4096, 64.0, True, "64"])
def test_bad_resolution_is_rejected(resolution):
    with pytest.raises(ValueError, match="resolution"):
        egg.mesh(resolution)


def test_numpy_integer_resolution_is_accepted():
    assert egg.mesh(np.int64(4)).vertex_count == 10


def test_egg_mesh_is_marked_closed_in_every_normal_mode():
    # The renderer culls back faces only of meshes that say they are closed.
    for mode in ("analytic", "none", "faceted"):
        assert egg.mesh(8, normals=mode).closed
