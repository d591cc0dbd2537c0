"""`explain` rasterises only a window around the pixels it explains: its answer must be the
whole frame's, term for term, at the object's inside, its edges and the image's border."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eggscene.config.loader import load_scene
from eggscene.cpu import explain as explaining
from eggscene.cpu import reference

ROOT = Path(__file__).resolve().parents[2]
SIZE = (64, 64)


def whole_frame(scene, pixels, size):
    """What explain gave before the window: the whole frame rasterised and tested."""
    drawn = reference.draw(scene, size)
    interior, _ = explaining._interior(scene, drawn)
    return [explaining._explain_one(scene, drawn, interior, x, y) for x, y in pixels]


@pytest.mark.parametrize("name", ["two_lights", "teapot", "three_light_types"])
def test_one_pixel_is_explained_as_in_the_whole_frame(name):
    scene = load_scene(ROOT / "scenes" / f"{name}.yaml")
    frame = reference.render_frame(scene, SIZE)
    ys, xs = np.nonzero(frame.covered)
    edge = frame.covered & ~frame.interior
    ey, ex = np.nonzero(edge)
    rng = np.random.default_rng(len(name))
    pixels = [(int(xs[i]), int(ys[i])) for i in rng.choice(len(xs), 6, replace=False)]
    pixels += [(int(ex[i]), int(ey[i])) for i in rng.choice(len(ex), 4, replace=False)]
    pixels += [(0, 0), (63, 63), (0, 63), (32, 0)]  # the image's border, background or not
    assert any(not frame.interior[y, x] for x, y in pixels)
    assert any(frame.interior[y, x] for x, y in pixels)
    expected = whole_frame(scene, pixels, SIZE)
    for (x, y), want in zip(pixels, expected, strict=True):
        (got,) = explaining.explain(scene, [(x, y)], SIZE)
        assert got.interior == want.interior == bool(frame.interior[y, x]), (x, y)
        np.testing.assert_array_equal(got.color, want.color)
        np.testing.assert_array_equal(got.rgb8, want.rgb8)
        assert (got.object is None) == (want.object is None)
        if want.sample is not None:
            for a, b in zip(got.sample.lights, want.sample.lights, strict=True):
                np.testing.assert_array_equal(a.diffuse, b.diffuse)
                np.testing.assert_array_equal(a.specular, b.specular)


def test_the_window_spares_the_interior_tests_reach():
    # 3 pixels beyond the pixel on every side, clamped to the image; rows from the bottom.
    assert explaining.window_around([(10, 20)], (64, 48)) == (7, 24, 14, 31)
    assert explaining.window_around([(0, 0)], (64, 48)) == (0, 44, 4, 48)
    assert explaining.window_around([(5, 5), (60, 40)], (64, 48)) == (2, 4, 64, 46)


def test_a_light_far_away_gives_finite_terms_and_strict_json(capsys):
    import json

    from eggscene.cli import main

    teapot = str(Path(__file__).resolve().parents[2] / "scenes" / "teapot.yaml")
    sets = ["--set", "lights[0].position=[1e300, 1e300, 1e300]"]
    for attenuation in ("{constant: 1, linear: 0.05, quadratic: 0.001}",
                        "{constant: 1, linear: 0, quadratic: 0}"):  # fmt: skip
        args = ["explain", teapot, "--pixel", "400,400", "--no-gpu", "--json", *sets,
                "--set", f"lights[0].attenuation={attenuation}"]  # fmt: skip
        assert main(args) == 0
        out = capsys.readouterr().out

        def refuse(name: str) -> None:
            raise AssertionError(f"{name} is not JSON")

        (pixel,) = json.loads(out, parse_constant=refuse)
        (light,) = pixel["lights"]
        assert light["L"] == pytest.approx([3**-0.5] * 3)  # towards it, not 0
        assert light["distance"] == pytest.approx(3**0.5 * 1e300)
        assert 0 <= light["attenuation"] <= 1
        assert all(0 <= c <= 1 for c in pixel["clamped"])


def test_strict_json_has_no_nan_or_infinity():
    from eggscene.commands.common import strict_json

    assert strict_json({"a": [float("nan"), 1.0, float("inf")], "b": (2.0,)}) == {
        "a": [None, 1.0, None], "b": [2.0]}


def test_explain_memory_follows_the_window_not_the_frame():
    import tracemalloc

    scene = load_scene(Path(__file__).resolve().parents[2] / "scenes" / "teapot.yaml")
    explaining.explain(scene, [(10, 10)], (64, 64))  # imports and caches out of the count
    tracemalloc.start()
    (e,) = explaining.explain(scene, [(4096, 4096)], (8192, 8192))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert e.sample is not None
    assert peak < 50e6, peak  # measured 1.3 MB; the frame's buffers were 3.3 GB
