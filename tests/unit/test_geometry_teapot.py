"""GLUT's solid teapot: freeglut 3's patches, frame and tessellation, exact outward normals."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest

from eggscene.geometry import build, teapot, teapot_data
from eggscene.scene import Teapot
from tools import numerics

QUARTER = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=np.float64)  # freeglut's 90 deg


def angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between vectors along the last axis, accurate near 0 (unlike arccos)."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def freeglut_patch_points(n: int, size: float) -> tuple[np.ndarray, np.ndarray]:
    """freeglut 3's fghTeaset for glutSolidTeapot, transcribed literally (no welding).

    Control points scaled and turned as in fghTeaset, evaluated with bernstein3 as in
    evalBezierWithNorm (normal = dP/dv x dP/du, first row overwritten by (0, +-1, 0) on the
    lid's patch 3 and the bottom's patch 5), then copied by rotOrReflect.
    """
    x = np.arange(n) / (n - 1.0)
    b0 = np.stack([comb(3, i) * x**i * (1 - x) ** (3 - i) for i in range(4)], axis=1)
    b1 = np.stack([-3 * (1 - x) ** 2, 3 * (1 - x) ** 2 - 6 * x * (1 - x),
                   6 * x * (1 - x) - 3 * x**2, 3 * x**2], axis=1)  # fmt: skip
    verts, norms = [], []
    for p, indices in enumerate(teapot_data.PATCHES):
        data = teapot_data.CONTROL_POINTS[indices]
        cp = np.stack([data[:, 0], data[:, 2] - 1.575, -data[:, 1]], axis=1) * size / 2
        cp = cp.reshape(4, 4, 3)
        vert = np.einsum("ui,vj,ijc->uvc", b0, b0, cp)
        tan1 = np.einsum("ui,vj,ijc->uvc", b0, b1, cp)
        tan2 = np.einsum("ui,vj,ijc->uvc", b1, b0, cp)
        with np.errstate(invalid="ignore", divide="ignore"):
            norm = np.cross(tan1, tan2)
            norm /= np.linalg.norm(norm, axis=-1, keepdims=True)
        if p in (3, 5):
            norm[0] = (0.0, 1.0 if p == 3 else -1.0, 0.0)
        if p < 6:
            for k in range(4):
                turn = np.linalg.matrix_power(QUARTER, k)
                verts.append(vert @ turn.T)
                norms.append(norm @ turn.T)
        else:
            flip = np.array([1.0, 1.0, -1.0])
            verts += [vert, vert[::-1] * flip]
            norms += [norm, norm[::-1] * flip]
    return np.stack(verts), np.stack(norms)


def oriented_triangles(triangles: np.ndarray) -> set:
    """Triangles as index triples rotated to start at their smallest (which keeps winding)."""
    corners = [tuple(t) for t in np.asarray(triangles).tolist()]
    return {min(c[i:] + c[:i] for i in range(3)) for c in corners}


def vertex_count(n: int) -> int:
    """Welded vertices for resolution n >= 2.

    The 24 turned patches form two stacks of rings; a ring of 4 quarters has 4 (n-1) points
    per row (neighbouring quarters share their side edges). The pot: rim n rows, body n-1 and
    n-1 more (each shares its top row), bottom n-2 (its outer row is the body's lowest, its
    inner row the base's centre, 1 point): (4n-4) rows + 1. The lid: knob n-1 rows plus its
    apex (1 point, see `teapot`), outer lid n-1: (2n-2) rows + 1. Handle and spout are 2
    stacked patches each, in 2 mirrored halves sharing both side edges: 2 (n-1) points per
    row, 2n-1 rows each.
    """
    rings = 4 * (n - 1) * ((4 * n - 4) + (2 * n - 2)) + 2
    tubes = 2 * 2 * (n - 1) * (2 * n - 1)
    return rings + tubes  # = 4 (n-1) (8n-7) + 2


def triangle_count(n: int) -> int:
    """2 (n-1)^2 per patch, less the n-1 per apex patch (8) with two corners on the apex; at
    n = 2 also the spout tip's 4, whose corners all lie on one line."""
    return 32 * 2 * (n - 1) ** 2 - 8 * (n - 1) - (4 if n == 2 else 0)


# --- the patches ------------------------------------------------------------------------------


def test_thirty_two_patches_from_ten():
    assert teapot_data.PATCHES.shape == (10, 16)
    assert teapot_data.CONTROL_POINTS.shape == (129, 3)
    assert teapot.CONTROL_NETS.shape == (teapot.PATCH_COUNT, 4, 4, 3) == (32, 4, 4, 3)
    parts = {name: teapot.PATCH_PARTS.count(name) for name in set(teapot.PATCH_PARTS)}
    assert parts == {"rim": 4, "body": 8, "lid": 8, "bottom": 4, "handle": 4, "spout": 4}
    positions, normals = teapot.patch_points(8)
    assert positions.shape == normals.shape == (32, 8, 8, 3)


def test_patch_points_are_freeglut_solid_teapot():
    """Same 32 patches, order, frame (size/2, y up, -1.575 offset), grid and normals."""
    for n, size in ((8, 1.0), (5, 2.5)):
        ours, our_normals = teapot.patch_points(n, size)
        theirs, their_normals = freeglut_patch_points(n, size)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-14 * size)
        assert np.all(angle(our_normals, their_normals) < 1e-12)


def test_mesh_triangles_are_freeglut_triangles_wound_the_other_way():
    n = 6
    positions, normals = freeglut_patch_points(n, 1.0)
    positions[list(teapot.KNOB_PATCHES), 0] = (0.0, 0.7875, 0.0)  # our fan at the knob's top
    flat, flat_normals = positions.reshape(-1, 3), normals.reshape(-1, 3)
    grid = np.arange(32 * n * n).reshape(32, n, n)
    row1, row2 = grid[:, :-1, :-1], grid[:, 1:, :-1]
    theirs = np.concatenate(  # fghTeaset's ABC ACD, where B and C are one row lower
        [np.stack([row1, row2, row2 + 1], -1), np.stack([row1, row2 + 1, row1 + 1], -1)]
    ).reshape(-1, 3)
    m = teapot.mesh(n, dtype=np.float64)
    # name freeglut's points by our vertex at their place with their normal (the handle's end
    # touches the body at (-1, -0.3375, 0): two vertices in one place)
    distance = np.linalg.norm(flat[:, None] - m.positions[None], axis=-1)
    distance += angle(flat_normals[:, None], m.normals[None])
    ours = np.argmin(distance, axis=1)
    assert np.all(distance[np.arange(len(flat)), ours] < 1e-12)
    assert len(np.unique(ours)) == m.vertex_count
    theirs = ours[theirs[:, ::-1]]
    a, b, c = theirs.T
    theirs = theirs[(a != b) & (b != c) & (c != a)]  # at the apexes
    assert oriented_triangles(m.triangles) == oriented_triangles(theirs)


def test_data_symmetries_catch_typos():
    """Facts of Newell's data that a mistyped coordinate would break."""
    nets = teapot.CONTROL_NETS
    swap_xz = np.array([[0, 0, 1], [0, 1, 0], [1, 0, 0]], dtype=np.float64)
    for p in range(0, 24, 4):
        # a quarter's v = 0 side is its v = 1 side turned a quarter, so the four close up
        # (the bottom's v runs the other way round)
        first, last = (0, 3) if p != 20 else (3, 0)
        assert np.array_equal(nets[p, :, last] @ QUARTER.T, nets[p, :, first])
        # and each quarter is symmetric about its diagonal x = z
        assert np.array_equal(nets[p, :, ::-1] @ swap_xz.T, nets[p])
    for p in range(24, 32):  # handle and spout halves meet in the z = 0 plane
        assert np.all(nets[p, :, [0, 3], 2] == 0)
    # where patches meet, the nets are tangent-continuous (3 collinear control points)
    seams = [(0, 4), (4, 8), (12, 16), (24, 26), (28, 30)]  # (upper, lower): last row, first row
    for upper, lower in seams:
        before, at, after = nets[upper, 2], nets[upper, 3], nets[lower, 1]
        assert np.array_equal(at, nets[lower, 0])
        np.testing.assert_allclose(np.cross(at - before, after - at), 0, atol=1e-12)
    before, at, after = nets[8, 2], nets[8, 3], nets[20, 2, ::-1]  # bottom meets v reversed
    assert np.array_equal(at, nets[20, 3, ::-1])
    np.testing.assert_allclose(np.cross(at - before, after - at), 0, atol=1e-12)


# --- counts, extent, exact vertices -----------------------------------------------------------


@pytest.mark.parametrize("n", [2, 3, 5, 8, 13])
def test_vertex_and_triangle_counts(n):
    m = teapot.mesh(n)
    assert (m.vertex_count, m.triangle_count) == (vertex_count(n), triangle_count(n))


def test_default_counts():
    m = teapot.mesh()
    assert (m.vertex_count, m.triangle_count) == (1598, 3080)
    assert teapot.DEFAULT_RESOLUTION == 8


def test_bounding_box_is_freeglut_s():
    """Newell's extent x in [-3, 3.434], y in [-2, 2], z in [0, 3.15], through freeglut's
    (x, z - 1.575, -y) / 2."""
    # the spout tip's outer edge, x = cubic(3.3, 3.525, 3.45, 3.2), peaks where its derivative
    # 0.225 - 0.6 u + 0.125 u^2 is zero
    u = (0.6 - np.sqrt(0.6**2 - 4 * 0.125 * 0.225)) / (2 * 0.125)
    x_max = np.dot([comb(3, i) * u**i * (1 - u) ** (3 - i) for i in range(4)],
                   [3.3, 3.525, 3.45, 3.2])  # fmt: skip
    assert x_max == pytest.approx(3.43408, abs=1e-5)
    m = teapot.mesh(8, dtype=np.float64)
    np.testing.assert_array_equal(m.positions.min(axis=0), [-1.5, -0.7875, -1.0])
    np.testing.assert_array_equal(m.positions.max(axis=0)[1:], [0.7875, 1.0])
    grid_x = max(np.dot([comb(3, i) * k**i * (1 - k) ** (3 - i) for i in range(4)],
                        [3.3, 3.525, 3.45, 3.2]) for k in np.arange(8) / 7)  # fmt: skip
    assert m.positions[:, 0].max() == pytest.approx(grid_x / 2, abs=1e-14)
    assert grid_x / 2 < x_max / 2
    positions, _ = teapot.evaluate(30, u, 1.0)  # the spout tip's outer edge
    assert positions[0] == pytest.approx(x_max / 2, abs=1e-14)
    k = np.linspace(0, 1, 61)
    dense, _ = teapot.evaluate(np.arange(32)[:, None, None], k[:, None], k)  # all of it
    assert dense[..., 0].max() == pytest.approx(x_max / 2, abs=1e-4)
    assert dense[..., 0].max() <= x_max / 2 + 1e-15
    np.testing.assert_array_equal(dense.min(axis=(0, 1, 2)), [-1.5, -0.7875, -1.0])
    np.testing.assert_array_equal(dense.max(axis=(0, 1, 2))[1:], [0.7875, 1.0])


def test_control_points_are_mesh_vertices_exactly():
    """Patch corners lie on the surface: freeglut's transform of them is a vertex, bit for bit."""
    newell = {  # Newell's (x, y, z) -> glutSolidTeapot(1)'s (x, z - 1.575, -y) / 2
        (0.0, 0.0, 3.15): (0.0, 0.7875, 0.0),  # the knob's top
        (0.0, 0.0, 0.0): (0.0, -0.7875, 0.0),  # the centre of the base
        (0.0, -2.0, 0.9): (0.0, -0.3375, 1.0),  # the body's widest ring
        (-3.0, 0.0, 1.8): (-1.5, 0.1125, 0.0),  # the handle's outermost
        (3.2, 0.0, 2.4): (1.6, 0.4125, 0.0),  # the spout's tip
        (1.4, 0.0, 2.4): (0.7, 0.4125, 0.0),  # the rim's inner edge
    }
    for dtype in (np.float64, np.float32):
        vertices = {tuple(p) for p in teapot.mesh(8, dtype=dtype).positions.tolist()}
        for (x, y, z), expected in newell.items():
            point = np.array([x, z - teapot_data.Z_OFFSET, -y]) / 2 + 0.0
            np.testing.assert_allclose(point, expected, atol=1e-15)
            assert tuple(point.astype(dtype).tolist()) in vertices
        corners = teapot.CONTROL_NETS[:, [0, 0, 3, 3], [0, 3, 0, 3]].reshape(-1, 3)
        for corner in corners.astype(dtype).tolist():
            assert tuple(corner) in vertices


def test_shared_edges_are_bit_identical():
    positions, _ = teapot.patch_points(11)
    for p in range(24):  # quarter turns meet side by side (the bottom's v runs the other way)
        first, last = (0, -1) if p not in teapot.BOTTOM_PATCHES else (-1, 0)
        assert np.array_equal(positions[p, :, first], positions[p - p % 4 + (p + 1) % 4, :, last])
    for upper, lower in [(0, 4), (4, 8), (12, 16)]:
        for k in range(4):  # stacked rings meet row to row
            assert np.array_equal(positions[upper + k, -1], positions[lower + k, 0])
    for upper, lower in [(24, 26), (28, 30)]:  # so do the tubes; mirrored halves run upwards
        assert np.array_equal(positions[upper, -1], positions[lower, 0])
        assert np.array_equal(positions[upper + 1, 0], positions[lower + 1, -1])
    for k in range(4):  # the bottom meets the body with v reversed
        assert np.array_equal(positions[8 + k, -1], positions[20 + k, -1, ::-1])
    for p in range(24, 32, 2):  # mirrored halves meet with u reversed, on both sides
        for side in (0, -1):
            assert np.array_equal(positions[p, :, side], positions[p + 1, ::-1, side])


def test_mesh_has_no_cracks():
    """Welded, the only open edges are the teapot's real openings, each a closed loop: the rim's
    inner edge and the lid's outer edge (4 (n-1) edges each), the ends of handle and spout
    (2 (n-1) each)."""
    n = 9
    m = teapot.mesh(n, dtype=np.float64)
    edges = np.sort(m.triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1).astype(np.int64)
    _, uses = np.unique(edges, axis=0, return_counts=True)
    assert np.all(uses <= 2)
    assert np.count_nonzero(uses == 1) == 2 * 4 * (n - 1) + 4 * 2 * (n - 1)


def test_weld_on_patch_edges_equals_full_weld():
    positions, normals = teapot.patch_points(9)
    points, point_normals = positions.reshape(-1, 3), normals.reshape(-1, 3)
    everywhere = teapot._weld(points, point_normals)
    edges_only = teapot._weld(points, point_normals, teapot._edge_points(9))
    for a, b in zip(everywhere, edges_only, strict=True):
        np.testing.assert_array_equal(a, b)


def test_handle_end_on_the_body_is_not_welded():
    """The handle's lower end touches the body at a vertex: same position, normals far apart."""
    m = teapot.mesh(8, dtype=np.float64)
    end = teapot.CONTROL_NETS[26, 3, 0]  # Newell's (-2, 0, 0.9), also the body's (-2, 0, 0.9)
    np.testing.assert_array_equal(end, teapot.CONTROL_NETS[10, 0, 0])  # turned 180 deg
    at = np.flatnonzero(np.all(m.positions == end, axis=1))
    assert len(at) == 2
    assert angle(m.normals[at[0]], m.normals[at[1]]) > 0.1


# --- normals ----------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype, tol", [(np.float64, 1e-14), (np.float32, 1e-6)])
def test_normals_unit_and_finite(dtype, tol):
    for n in (2, 8, 32):
        normals = teapot.mesh(n, dtype=dtype).normals
        assert normals.dtype == dtype and np.all(np.isfinite(normals))
        np.testing.assert_allclose(np.linalg.norm(normals.astype(np.float64), axis=1), 1, atol=tol)


def test_normals_match_finite_differences():
    rng = np.random.default_rng(5)
    patch = np.repeat(np.arange(32), 200)
    u, v = rng.uniform(0.002, 0.998, (2, patch.size))
    _, normals = teapot.evaluate(patch, u, v)
    h = 1e-5
    du = (teapot.evaluate(patch, u + h, v)[0] - teapot.evaluate(patch, u - h, v)[0]) / (2 * h)
    dv = (teapot.evaluate(patch, u, v + h)[0] - teapot.evaluate(patch, u, v - h)[0]) / (2 * h)
    assert np.max(angle(normals, np.cross(dv, du))) < 1e-8


def test_mesh_normals_are_the_patches():
    positions, normals = teapot.patch_points(8)
    k = np.arange(8) / 7
    p, u, v = np.meshgrid(np.arange(32), k, k, indexing="ij")
    at, normal_at = teapot.evaluate(p, u, v)
    np.testing.assert_allclose(at, positions, atol=1e-15)
    assert np.max(angle(normal_at, normals)) < 1e-13


def test_apex_normals_are_their_limits():
    """At the knob's top and the base's centre the normal is (0, +-1, 0), the limit of the
    normals approaching the corner from inside the patch, from any direction."""
    for patch, u0, v0 in teapot.DEGENERATE_CORNERS:
        expected = (0.0, 1.0, 0.0) if patch in teapot.KNOB_PATCHES else (0.0, -1.0, 0.0)
        _, normal = teapot.evaluate(patch, u0, v0)
        assert angle(normal, expected) < 1e-15
        for direction in np.linspace(0, np.pi / 2, 7):
            eps = np.array([1e-3, 1e-4, 1e-5, 1e-6])
            u = u0 + eps * np.cos(direction)
            v = abs(v0 - eps * np.sin(direction))  # into the patch from v = 0 or v = 1
            _, near = teapot.evaluate(patch, u, v)
            errors = angle(near, expected)
            assert np.all(errors < 20 * eps)  # converges linearly
    m = teapot.mesh(16, dtype=np.float64)
    for point, expected in [((0, 0.7875, 0), (0, 1, 0)), ((0, -0.7875, 0), (0, -1, 0))]:
        at = np.flatnonzero(np.all(m.positions == point, axis=1))
        assert len(at) == 1  # one vertex for the whole apex
        assert angle(m.normals[at[0]], np.array(expected, float)) < 1e-15


def winding_number(points: np.ndarray, m) -> np.ndarray:
    """Generalised winding number of the mesh around each point (van Oosterom-Strackee)."""
    corners = m.positions.astype(np.float64)[m.triangles]  # (T, 3, 3)
    a, b, c = (corners[None, :, i] - points[:, None] for i in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
    det = np.sum(a * np.cross(b, c), axis=-1)
    dot = lambda x, y: np.sum(x * y, axis=-1)  # noqa: E731
    den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb
    return np.sum(2 * np.arctan2(det, den), axis=1) / (4 * np.pi)


def test_normals_point_outward():
    """A step along the normal leaves the teapot's volume, a step against it enters it."""
    m = teapot.mesh(8, dtype=np.float64)
    positions, normals = teapot.patch_points(8)
    at = positions[:, 1:-1:2, 1:-1:2].reshape(-1, 3)  # interior vertices of every patch
    normal = normals[:, 1:-1:2, 1:-1:2].reshape(-1, 3)
    outside = winding_number(at + 1e-3 * normal, m)
    inside = winding_number(at - 1e-3 * normal, m)
    assert np.all(inside - outside > 0.9)


def test_winding_agrees_with_normals():
    for n in (8, 32):
        m = teapot.mesh(n, dtype=np.float64)
        faces = m.face_normals()
        corners = m.normals[m.triangles]  # (T, 3 corners, 3)
        assert np.all(np.einsum("tj,tkj->tk", faces, corners) > 0)
    # consistently oriented: no edge is walked twice in the same direction
    directed = m.triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).astype(np.int64)
    assert len(np.unique(directed, axis=0)) == len(directed)


@pytest.mark.parametrize("n", [2, 3, 8])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_no_degenerate_triangles(n, dtype):
    m = teapot.mesh(n, dtype=dtype)
    t = m.triangles
    assert np.all((t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0]))
    p = m.positions.astype(np.float64)[t]
    assert np.all(np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1) > 0)
    assert t.dtype == np.uint32 and t.max() < m.vertex_count


# --- arguments --------------------------------------------------------------------------------


def test_size_scales_positions_linearly():
    one, big = teapot.mesh(8, size=1.0, dtype=np.float64), teapot.mesh(8, 2.5, dtype=np.float64)
    np.testing.assert_array_equal(big.positions, 2.5 * one.positions)
    np.testing.assert_array_equal(big.normals, one.normals)
    np.testing.assert_array_equal(big.triangles, one.triangles)


def test_dtypes():
    default = teapot.mesh()
    assert default.positions.dtype == default.normals.dtype == np.float32
    exact = teapot.mesh(dtype=np.float64)
    assert exact.positions.dtype == exact.normals.dtype == np.float64
    np.testing.assert_array_equal(default.positions, exact.positions.astype(np.float32))
    np.testing.assert_array_equal(default.triangles, exact.triangles)


def test_normal_modes():
    none = teapot.mesh(8, normals="none")
    np.testing.assert_array_equal(none.normals, np.broadcast_to([0, 0, 1], none.normals.shape))
    faceted = teapot.mesh(8, normals="faceted")
    assert faceted.vertex_count == 3 * faceted.triangle_count == 3 * 3080
    assert faceted.normals.dtype == np.float32
    with pytest.raises(ValueError, match="normals"):
        teapot.mesh(8, normals="smooth")


@pytest.mark.parametrize("resolution", [1, 257, 0, -8])
def test_resolution_out_of_range(resolution):
    with pytest.raises(ValueError, match="resolution"):
        teapot.mesh(resolution)


@pytest.mark.parametrize("resolution", [8.0, True, "8"])
def test_resolution_not_an_int(resolution):
    with pytest.raises(TypeError, match="resolution"):
        teapot.mesh(resolution)


@pytest.mark.parametrize("size", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_size(size):
    with pytest.raises(ValueError, match="size"):
        teapot.mesh(8, size=size)


def test_build_dispatches_to_teapot():
    m = build(Teapot(resolution=5, size=2.0), dtype=np.float64)
    assert m.vertex_count == vertex_count(5)
    assert m.positions[:, 1].max() == pytest.approx(2 * 0.7875)


def test_evaluate_in_float32_is_float32_arithmetic_near_float64():
    """dtype=float32 rounds the nets and parameters and computes every step in float32: the
    result is float32 and within a few float32 ulps of the float64 evaluation."""
    rng = np.random.default_rng(5)
    patch = rng.integers(0, teapot.PATCH_COUNT, 500)
    u, v = rng.random(500), rng.random(500)
    u[:16] = 0.0  # the apex rows of the knob and bottom patches among them
    p64, n64 = teapot.evaluate(patch, u, v)
    p32, n32 = teapot.evaluate(patch, u, v, dtype=np.float32)
    assert p32.dtype == n32.dtype == np.float32
    assert np.abs(p32 - p64).max() < 1e-6  # positions are O(1) at size 1
    # the angle from atan2(|a x b|, a . b): arccos of a cosine near 1 would lose it
    assert numerics.angle_between(n32, n64).max() < 32 * np.finfo(np.float32).eps
    with pytest.raises(ValueError, match="float32 or float64"):
        teapot.evaluate(patch, u, v, dtype=np.float16)
