"""Mesh building: the egg and the teapot against per-vertex Python loops, the egg also
against a cos/sin floor."""

from __future__ import annotations

import math

import numpy as np

from tools.bench.figures import Result, measure


def egg_by_loop(n: int) -> tuple[list, list, list]:
    """The egg built as the exercise's C program does: a loop over the grid, the expanded
    polynomials and the raw cross-product normal, normalised per vertex. The baseline."""
    pts, nrm, tris = [], [], []
    for i in range(n + 1):
        u = i / n
        for j in range(n + 1):
            v = j / n
            c, s = math.cos(math.pi * v), math.sin(math.pi * v)
            f = -90 * u**5 + 225 * u**4 - 270 * u**3 + 180 * u**2 - 45 * u
            pts.append((f * c, 160 * u**4 - 320 * u**3 + 160 * u**2, f * s))
            fu = -450 * u**4 + 900 * u**3 - 810 * u**2 + 360 * u - 45
            xu, xv = fu * c, math.pi * (-f) * s
            yu = 640 * u**3 - 960 * u**2 + 320 * u
            zu, zv = fu * s, -math.pi * (-f) * c
            nx, ny, nz = yu * zv, zu * xv - xu * zv, -yu * xv
            length = math.sqrt(nx * nx + ny * ny + nz * nz) or 1.0
            nrm.append((nx / length, ny / length, nz / length))
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j
            tris.append((a, a + n + 1, a + 1))
            tris.append((a + 1, a + n + 1, a + n + 2))
    return pts, nrm, tris


def teapot_by_loop(n: int) -> tuple[list, list, list]:
    """The teapot built point by point, as freeglut's evaluators do: for each of the 32
    patches and each (u, v) of an n x n grid, the Bernstein sums for the point and its two
    tangents, their cross product normalised; two triangles per grid cell. The baseline."""
    from eggscene.geometry import teapot

    nets = teapot.CONTROL_NETS.tolist()
    pts, nrm, tris = [], [], []
    for net in nets:
        base = len(pts)
        for a in range(n):
            u = a / (n - 1)
            bu = [(1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u * u * (1 - u), u**3]
            du = [-3 * (1 - u) ** 2, 3 * (1 - u) * (1 - 3 * u), 3 * u * (2 - 3 * u), 3 * u * u]
            for b in range(n):
                v = b / (n - 1)
                bv = [(1 - v) ** 3, 3 * v * (1 - v) ** 2, 3 * v * v * (1 - v), v**3]
                dv = [-3 * (1 - v) ** 2, 3 * (1 - v) * (1 - 3 * v), 3 * v * (2 - 3 * v), 3 * v * v]
                p, pu, pv = [0.0] * 3, [0.0] * 3, [0.0] * 3
                for i in range(4):
                    for j in range(4):
                        c = net[i][j]
                        w, wu, wv = bu[i] * bv[j], du[i] * bv[j], bu[i] * dv[j]
                        for k in range(3):
                            p[k] += w * c[k]
                            pu[k] += wu * c[k]
                            pv[k] += wv * c[k]
                nx = pv[1] * pu[2] - pv[2] * pu[1]
                ny = pv[2] * pu[0] - pv[0] * pu[2]
                nz = pv[0] * pu[1] - pv[1] * pu[0]
                length = math.sqrt(nx * nx + ny * ny + nz * nz) or 1.0
                pts.append(tuple(p))
                nrm.append((nx / length, ny / length, nz / length))
        for a in range(n - 1):
            for b in range(n - 1):
                q = base + a * n + b
                tris.append((q, q + n, q + n + 1))
                tris.append((q, q + n + 1, q + 1))
    return pts, nrm, tris


def trig_floor(n: int) -> None:
    """The bare cost of cos and sin of pi v over the same (n + 1)^2 grid, in float32."""
    v = np.linspace(0, 1, n + 1, dtype=np.float32)
    grid = np.broadcast_to(v, (n + 1, n + 1)) * np.float32(np.pi)
    np.cos(grid)
    np.sin(grid)


def bench_meshes(quick: bool) -> list[Result]:
    from eggscene.geometry import egg, teapot

    runs = 3 if quick else 9
    results = []
    sizes = (64, 256) if quick else (64, 256, 1024)
    for n in sizes:
        ours = measure(lambda n=n: egg.mesh(n), runs)
        floor = measure(lambda n=n: trig_floor(n), runs)
        results.append(
            Result(
                "mesh",
                f"egg {n}: vs cos/sin floor",
                ours,
                "cos/sin floor",
                floor,
                "within 4x the floor",
                ours.median <= 4 * floor.median,
            )
        )
        # The loop takes seconds at 1024: fewer repeats there, and one untimed run in --quick.
        loop_runs, loop_warmup = (1, 0) if quick else ((3, 1) if n > 256 else (5, 1))
        loop = measure(lambda n=n: egg_by_loop(n), loop_runs, warmup=loop_warmup)
        results.append(
            Result(
                "mesh",
                f"egg {n}: vs per-vertex loop",
                ours,
                "per-vertex Python loop",
                loop,
                ">= 100x faster at 256" if n == 256 else None,
                loop.median >= 100 * ours.median if n == 256 else None,
                {"times_faster": loop.median / ours.median},
            )
        )
    pot = measure(lambda: teapot.mesh(8), runs)
    pot_loop = measure(lambda: teapot_by_loop(8), 1 if quick else 5, warmup=0 if quick else 1)
    results.append(
        Result(
            "mesh",
            "teapot 8 (default): vs per-vertex loop",
            pot,
            "per-vertex Python Bernstein loop",
            pot_loop,
            extra={"times_faster": pot_loop.median / pot.median},
        )
    )
    return results
