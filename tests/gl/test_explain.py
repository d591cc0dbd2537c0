"""`eggscene explain` against the GPU: the explained colour of a pixel is the GPU's pixel.

200 seeded random interior pixels per case (every option, light type and seed scene of
test_gpu_vs_reference), at 96x96: within 1 level of 255. ``pytest -s`` prints the table.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_gpu_vs_reference import (
    FLAT_EDGE_MARGIN,
    LIGHT_TYPES,
    OPTIONS,
    SCENES,
    SEEDS,
    SIZE,
    cone_edges,
)

from eggscene.config.loader import load_scene
from eggscene.cpu import reference
from eggscene.cpu.explain import explain

PIXELS = 200
LIMIT = 1.0  # levels of 255

CASES = {**OPTIONS, **LIGHT_TYPES}


@pytest.fixture(scope="module")
def gpu(gl_context):
    from eggscene.gl import headless

    return headless


@pytest.fixture(scope="module")
def table():
    rows: list[tuple[str, int, float, float, int]] = []
    yield rows
    if rows:
        print(f"\n\nexplain vs GPU, {PIXELS} random interior pixels per case, levels of 255")
        print(f"  {'case':<52} {'pixels':>6} {'mean':>7} {'max':>7} {'8-bit max':>9}")
        for label, n, mean, worst, levels in rows:
            print(f"  {label:<52} {n:6d} {mean:7.3f} {worst:7.3f} {levels:9d}")


def agreement(gpu, scene, time: float, label: str, table, seed: int) -> float:
    image = gpu.render(scene, SIZE, time)
    frame = reference.render_frame(scene, SIZE, time)
    mask = frame.interior
    faceted = any(item.node.shape.normals == "faceted" for item in scene.draw_items(time))
    if scene.lighting.shading == "flat" or faceted:  # the colour jumps at triangle edges
        mask = mask & (frame.edge_distance > FLAT_EDGE_MARGIN)
    if any(li.type == "spot" for li in scene.lights):  # the spot factor jumps at the cone
        mask = mask & ~cone_edges(scene, time)
    ys, xs = np.nonzero(mask)
    assert len(xs) >= PIXELS, f"{label}: only {len(xs)} interior pixels"
    pick = np.random.default_rng(seed).choice(len(xs), PIXELS, replace=False)
    pixels = [(int(xs[i]), int(ys[i])) for i in pick]
    out = explain(scene, pixels, SIZE, time)
    assert all(e.object is not None and e.interior for e in out)
    gpu_pixels = np.array([image[y, x] for x, y in pixels], dtype=np.float64)
    diff = np.abs(gpu_pixels - np.array([e.color for e in out]) * 255)
    levels = int(np.abs(gpu_pixels - np.array([e.rgb8 for e in out])).max())
    table.append((label, PIXELS, float(diff.mean()), float(diff.max()), levels))
    return float(diff.max())


@pytest.mark.parametrize("label", list(CASES))
def test_explain_agrees_with_the_gpu_per_option(gpu, table, label):
    seed = list(CASES).index(label)
    worst = agreement(gpu, CASES[label], 0.0, label, table, seed)
    assert worst <= LIMIT, f"{label}: max {worst:.3f} levels"


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENES.glob("*.yaml")))
def test_explain_agrees_with_the_gpu_on_seed_scenes(gpu, table, name):
    scene = load_scene(SCENES / f"{name}.yaml")
    time = SEEDS.get(name, 0.0)
    worst = agreement(gpu, scene, time, f"scenes/{name}.yaml t={time}", table, seed=len(name))
    assert worst <= LIMIT, f"{name}: max {worst:.3f} levels"


def test_the_agreement_can_fail(gpu):
    # Not vacuous: the explanation of a different option (blinn for phong) is far off.
    phong = OPTIONS["phong model, phong shading, local viewer"]
    blinn = dataclasses.replace(phong, lighting=dataclasses.replace(phong.lighting,
                                                                    model="blinn"))  # fmt: skip
    image = gpu.render(phong, SIZE).astype(np.float64)
    frame = reference.render_frame(phong, SIZE)
    ys, xs = np.nonzero(frame.interior)
    pixels = list(zip(xs.tolist(), ys.tolist(), strict=True))
    out = explain(blinn, pixels, SIZE)
    diff = np.abs(image[ys, xs] - np.array([e.color for e in out]) * 255)
    assert diff.max() > 10 * LIMIT
