"""The expression graph (`eggscene.expression.dag`): derivatives that share their parts and
cost linear time and size, evaluations that visit each distinct node once and free values
after their last use, and the budget that refuses at `check` what would cost too much."""

from __future__ import annotations

import numpy as np
import pytest
from counted_work import lines_and_peak, lines_run

from eggscene import load_scene_text
from eggscene.config import expression as ex
from eggscene.errors import SceneError
from eggscene.geometry import bounds, parametric
from eggscene.scene import Parametric
from tools.bench.loading import COSTLY, nested, parametric_text


def test_derivatives_of_nested_products_grow_linearly():
    sizes = []
    for levels in (8, 16, 25, 32):
        node = ex.parse(nested(levels))
        d = ex.derivative(node, "u")
        dd = ex.derivative(d, "v")
        sizes.append((ex.program([node]).size, ex.program([d]).size, ex.program([dd]).size))
    for f, d, dd in sizes:
        assert d <= 8 * f and dd <= 8 * d, sizes
    # twice the levels, about twice the nodes: not 2 ** 8 times
    assert sizes[1][2] < 3 * sizes[0][2], sizes


def test_an_evaluation_computes_each_shared_node_once():
    x = ex.parse("sin(u*v)")
    shared = ex.num(1.0)
    graph = ex.Node("sum", (x, x, ex.Node("prod", (x, x), signs=(1, 1)), shared), signs=(1,) * 4)
    seen: list[ex.Node] = []
    value = ex.evaluate(graph, 0.3, 0.7, ex.MATH, trace=lambda n, *_: seen.append(n))
    assert value == pytest.approx(2 * np.sin(0.21) + np.sin(0.21) ** 2 + 1)
    assert len(seen) == len({id(n) for n in seen}) == ex.program([graph]).size


def test_values_are_freed_after_their_last_use():
    chain = ex.program([ex.parse("sin(" * 60 + "u" + ")" * 60)])
    assert (chain.size, chain.width) == (61, 2)  # an argument and its result
    code = ex.program([ex.derivative(ex.parse(nested(30)), "u")])
    assert code.width < code.size / 3, (code.size, code.width)


def _check_and_build(x: str, resolution: int) -> int:
    """The lines of eggscene run loading a parametric surface whose x is `x` and building its
    mesh, from cold caches."""

    def run() -> None:
        parametric.surface.cache_clear()
        bounds.coarse_box.cache_clear()
        mesh = parametric.mesh(load_scene_text(parametric_text(x, resolution)).objects[0].shape)
        assert np.isfinite(mesh.normals).all()

    return lines_run(run)


def test_the_red_teams_nested_formula_checks_and_builds_in_linear_work():
    """25 nested levels (the red team's formula) against 12: the lines run to check and build
    it grow with the levels (measured 104,119 against 44,456: 2.3x), where derivatives as
    trees would double with each level (8,192x). The time is tools.bench's (`--only loading`)."""
    small, large = (_check_and_build(nested(levels), 256) for levels in (12, 25))
    assert large < 3 * small, (small, large)


def test_normals_none_never_differentiates():
    shape = Parametric("u*cos(v)", "u*sin(v)", "v", grid=(8, 8), normals="none")
    parametric.surface.cache_clear()
    parametric.mesh(shape)
    assert "r_u" not in vars(parametric.of(shape)), "r_u was built for normals: none"


def test_a_costly_formula_is_refused_at_check_with_its_cost():
    text = parametric_text(COSTLY, 2048)  # 1,299 characters of 60 sines and cosines
    raised = []

    def refused() -> None:
        parametric.surface.cache_clear()
        bounds.coarse_box.cache_clear()
        with pytest.raises(SceneError) as caught:
            load_scene_text(text, "s.yaml")
        raised.append(caught)

    lines, peak = lines_and_peak(refused, memory=True)
    (caught,) = raised
    (problem,) = caught.value.problems
    assert problem.path == "objects[0].resolution"
    assert "operations a point" in problem.message and "over the budget" in problem.message
    coarse = parametric_text(COSTLY, 64)  # the same formula, coarser: fine
    parametric.surface.cache_clear()
    bounds.coarse_box.cache_clear()
    coarse_lines = lines_run(lambda: load_scene_text(coarse, "s.yaml"))
    # refused before any work that grows with the grid: no more lines than checking the
    # 64 x 64 one (measured 272,675 against 310,005), a MB where 2048 x 2048 points of x, y, z
    # alone would be 100 MB
    assert lines <= coarse_lines and peak < 10_000_000, (lines, coarse_lines, peak)
    # (the time of both is tools.bench's, `--only loading`)


def test_evaluation_memory_follows_blocks_not_the_grid():
    import tracemalloc

    s = parametric.surface("+".join(f"sin({k}*u+v)*cos(u*{k})" for k in range(60)), "v", "u")
    u, v = np.linspace(0, 1, 1000)[:, None], np.linspace(0, 1, 1000)[None, :]
    tracemalloc.start()
    out = parametric.vector(s.r_u, u, v)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    # measured 75 MB: the output (24 MB), u and v flat (16 MB), one block's values; the
    # whole grid's would be 181 values x 8 MB
    assert peak < parametric.EVALUATION_BYTES + out.nbytes + 16e6 + 8e6, peak


def test_a_large_surface_builds_within_its_memory_budget():
    import tracemalloc

    n = 1024
    shape = Parametric("(3 + cos(2*pi*v)) * cos(2*pi*u)", "sin(2*pi*v)",
                       "(3 + cos(2*pi*v)) * sin(2*pi*u)", grid=(n, n))  # fmt: skip
    tracemalloc.start()
    parametric.mesh(shape)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    # measured ~140 bytes a point at 2048 (580 MB RSS, from 3.8 GB); 400 before
    assert peak < parametric.EVALUATION_BYTES + 200 * (n + 1) ** 2, peak / (n + 1) ** 2
