"""A vectorised triangle rasteriser with a depth buffer, for the CPU lighting reference.

Pure numpy, no GL. It follows OpenGL's rules closely enough for pixel comparisons away from
silhouettes: pixel centres at (x + 0.5, y + 0.5) in window coordinates (row 0 at the bottom),
window depth interpolated linearly in screen space, attributes interpolated
perspective-correctly, depth test GL_LESS in draw order, no face culling.

The triangles are never looped over in Python: each triangle's bounding box is expanded into
candidate pixels in bulk (``np.repeat``), the candidates are tested with edge functions, and the
nearest fragment per pixel is picked with one sort per chunk of candidates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Candidate pixels tested at once: bounds the memory (about 200 bytes each) of one chunk.
CHUNK_CANDIDATES = 1 << 20


@dataclass(frozen=True, eq=False)
class Fragments:
    """The visible fragment of every covered pixel, after the depth test.

    Attributes
    ----------
    size : (width, height) of the viewport in pixels
    pixel : (F,) int64, flat index ``y * width + x`` in window coordinates (row 0 at the bottom)
    triangle : (F,) int64, index of the triangle that drew the pixel
    weights : (F, 3) float64, perspective-correct barycentric weights of the triangle's
        corners (sum to 1), for interpolating vertex attributes
    depth : (F,) float64, window-space depth in [0, 1]
    edge_distance : (F,) float64, distance in pixels from the pixel centre to the nearest edge
        of its triangle (small values mark pixels whose owner a float32 rasteriser may pick
        differently)
    """

    size: tuple[int, int]
    pixel: np.ndarray
    triangle: np.ndarray
    weights: np.ndarray
    depth: np.ndarray
    edge_distance: np.ndarray


def to_window(clip: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Clip-space vertices to window coordinates, as the viewport transform does.

    Parameters
    ----------
    clip : (V, 4) float64, clip space, all w > 0
    size : (width, height) in pixels

    Returns
    -------
    (V, 3) float64: x, y in pixels (origin bottom-left), depth in [0, 1] inside the frustum
    """
    width, height = size
    ndc = clip[:, :3] / clip[:, 3:4]
    return np.column_stack(
        [(ndc[:, 0] + 1) * (width / 2), (ndc[:, 1] + 1) * (height / 2), (ndc[:, 2] + 1) / 2]
    )


def rasterize(
    clip: np.ndarray,
    triangles: np.ndarray,
    size: tuple[int, int],
    window: tuple[int, int, int, int] | None = None,
    subpixel_bits: int | None = None,
) -> Fragments:
    """Rasterise indexed triangles with a depth test and return the visible fragments.

    Parameters
    ----------
    clip : (V, 4) float, clip-space vertex positions
    triangles : (T, 3) int, vertex indices; both windings are drawn (no culling)
    size : (width, height) of the viewport in pixels
    window : (x0, y0, x1, y1), pixels x0 <= x < x1, y0 <= y < y1 (window coordinates,
        bottom row 0): only these are rasterised, each exactly as in the whole viewport (a
        pixel's fragment depends on no other pixel), at a cost that follows the window's
        size, not the viewport's (`explain`'s one pixel)
    subpixel_bits : round each vertex's window x and y to 1 / 2^bits of a pixel first, as a
        GPU rasteriser holds vertices in fixed point (GL_SUBPIXEL_BITS: SwiftShader has 4);
        None: exact, in float64

    Returns
    -------
    Fragments
        One per covered pixel, nearest first by window depth; ties go to the earlier triangle.

    Notes
    -----
    Triangles with a vertex at or behind the eye (w <= 0) are dropped rather than clipped;
    triangles that only cross the near or far plane are handled exactly, by discarding the
    fragments whose depth falls outside [0, 1] (what clipping against those planes amounts to).
    A pixel centre exactly on an edge shared by two triangles is covered by both and the depth
    test decides; OpenGL's top-left rule would give it to one, which only matters on
    silhouettes, where comparisons do not look.
    """
    width, height = size
    clip = np.asarray(clip, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    w = clip[:, 3]
    keep = np.all(w[triangles] > 0, axis=1)
    tri_ids = np.flatnonzero(keep)
    tris = triangles[keep]

    win = to_window(np.where(w[:, None] > 0, clip, 1.0), size)  # w <= 0 rows are unused
    if subpixel_bits is not None:
        grid = float(2**subpixel_bits)
        win[:, :2] = np.round(win[:, :2] * grid) / grid
    x, y, z = (win[tris, i] for i in range(3))  # (T', 3) each: per corner
    inv_w = 1.0 / w[tris]  # (T', 3)

    # Twice the signed screen area; degenerate (edge-on) triangles cover nothing.
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    ok = np.abs(area) > 1e-12
    # Pixels whose centres x + 0.5 lie within the bounding box, clamped to the viewport (or
    # the window).
    x0, y0, x1, y1 = window if window is not None else (0, 0, width, height)
    x0, x1 = max(0, min(x0, width)), max(0, min(x1, width))
    y0, y1 = max(0, min(y0, height)), max(0, min(y1, height))
    ix0 = np.clip(np.ceil(x.min(axis=1) - 0.5), x0, x1).astype(np.int64)
    ix1 = np.clip(np.floor(x.max(axis=1) - 0.5), x0 - 1, x1 - 1).astype(np.int64)
    iy0 = np.clip(np.ceil(y.min(axis=1) - 0.5), y0, y1).astype(np.int64)
    iy1 = np.clip(np.floor(y.max(axis=1) - 0.5), y0 - 1, y1 - 1).astype(np.int64)
    bw = np.maximum(ix1 - ix0 + 1, 0)
    bh = np.maximum(iy1 - iy0 + 1, 0)
    counts = np.where(ok, bw * bh, 0)

    # Edge i is opposite corner i; its length converts an edge function into a distance.
    edge_len = np.stack(
        [
            np.hypot(x[:, (i + 2) % 3] - x[:, (i + 1) % 3], y[:, (i + 2) % 3] - y[:, (i + 1) % 3])
            for i in range(3)
        ],
        axis=1,
    )

    # Buffers of the window's pixels only: the viewport's would be 48 bytes a pixel (3.2 GB
    # at 8192 x 8192) for explain's 7 x 7.
    ww, wh = max(x1 - x0, 0), max(y1 - y0, 0)
    zbuf = np.full(ww * wh, np.inf)
    owner = np.full(ww * wh, -1, dtype=np.int64)
    best_weights = np.zeros((ww * wh, 3))
    best_edge = np.zeros(ww * wh)

    for chunk in _chunks(counts, CHUNK_CANDIDATES):
        c = counts[chunk]
        t = np.repeat(chunk, c)  # (K,) local triangle index of each candidate
        start = np.repeat(np.cumsum(c) - c, c)
        k = np.arange(t.size) - start
        px = ix0[t] + k % bw[t]
        py = iy0[t] + k // bw[t]
        cx, cy = px + 0.5, py + 0.5

        xt, yt = x[t], y[t]  # (K, 3)
        # Barycentric coordinate of corner i: the edge function of the opposite edge / area.
        b = np.empty((t.size, 3))
        for i in range(3):
            j, m = (i + 1) % 3, (i + 2) % 3
            b[:, i] = (xt[:, m] - xt[:, j]) * (cy - yt[:, j]) - (yt[:, m] - yt[:, j]) * (
                cx - xt[:, j]
            )
        b /= area[t][:, None]
        depth = np.einsum("ki,ki->k", b, z[t])
        inside = np.all(b >= 0, axis=1) & (depth >= 0) & (depth <= 1)
        if not inside.any():
            continue
        t, px, py, b, depth = t[inside], px[inside], py[inside], b[inside], depth[inside]
        pix = (py - y0) * ww + (px - x0)  # in the window's buffers

        # Nearest per pixel inside the chunk; ties to the earlier triangle, as GL_LESS does.
        order = np.lexsort((t, depth, pix))
        first = np.ones(order.size, dtype=bool)
        first[1:] = pix[order[1:]] != pix[order[:-1]]
        sel = order[first]
        pix, t, b, depth = pix[sel], t[sel], b[sel], depth[sel]

        # Chunks are in draw order, so a later chunk wins only when strictly nearer.
        win_mask = depth < zbuf[pix]
        pix, t, b, depth = pix[win_mask], t[win_mask], b[win_mask], depth[win_mask]
        zbuf[pix] = depth
        owner[pix] = t
        q = b * inv_w[t]
        best_weights[pix] = q / q.sum(axis=1, keepdims=True)
        best_edge[pix] = np.min(b * (np.abs(area[t])[:, None] / edge_len[t]), axis=1)

    covered = np.flatnonzero(owner >= 0)
    ly, lx = np.divmod(covered, max(ww, 1))
    return Fragments(
        size=(width, height),
        pixel=(ly + y0) * width + (lx + x0),  # the viewport's flat index, ascending as before
        triangle=tri_ids[owner[covered]],
        weights=best_weights[covered],
        depth=zbuf[covered],
        edge_distance=best_edge[covered],
    )


def _chunks(counts: np.ndarray, limit: int) -> list[np.ndarray]:
    """Split triangle indices, in order, into runs whose candidate counts sum to <= `limit`.

    A single triangle larger than `limit` gets a run of its own.
    """
    total = np.cumsum(counts)
    if total.size == 0 or total[-1] == 0:
        return []
    runs: list[np.ndarray] = []
    begin = 0
    n = counts.size
    while begin < n:
        base = total[begin - 1] if begin > 0 else 0
        end = int(np.searchsorted(total, base + limit, side="right"))
        end = max(end, begin + 1)
        idx = np.arange(begin, end)
        idx = idx[counts[idx] > 0]
        if idx.size:
            runs.append(idx)
        begin = end
    return runs
