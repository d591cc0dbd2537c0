"""tools.numerics: the angles, the partials and their stencils."""

from __future__ import annotations

import numpy as np
import pytest

from eggscene.geometry import egg
from tools import numerics

pytest.importorskip("mpmath")  # the angles' fallback


def test_angle_between_resolves_tiny_angles():
    a = np.array([[1.0, 0.0, 0.0]])
    b = np.array([[1.0, 1e-12, 0.0]])
    assert numerics.angle_between(a, b)[0] == pytest.approx(1e-12, rel=1e-12)
    assert numerics.angle_between(a, -a)[0] == pytest.approx(np.pi)
    # acos(a . b) would give 0 here: 1 - 1e-24 / 2 rounds to 1
    assert numerics.angle_between(a * 5, b * 3)[0] > 0


def test_angle_to_reference_resolves_below_float64_spacing():
    hi = np.array([[0.6, 0.8, 0.0]])
    lo = np.zeros_like(hi)
    nudged = hi + np.array([[0.0, 0.0, 1e-17]])  # z of 1e-17 is representable
    angle = numerics.angle_to_reference(nudged, (hi, lo))[0]
    assert angle == pytest.approx(1e-17, rel=1e-2)


def test_complex_step_partials_match_the_exact_derivative():
    u, v = np.array([0.3, 0.5 - 1e-9]), np.array([0.7, 0.1])
    r_u, r_v = numerics.partials(egg.position, u, v, "complex", 1e-30)
    f1 = -450 * u**4 + 900 * u**3 - 810 * u**2 + 360 * u - 45
    g1 = 640 * u**3 - 960 * u**2 + 320 * u
    expected = np.stack([f1 * np.cos(np.pi * v), g1, f1 * np.sin(np.pi * v)], axis=-1)
    np.testing.assert_allclose(r_u[0], expected[0], rtol=1e-14)
    assert np.abs(r_v[:, 1]).max() == 0


@pytest.mark.parametrize(("method", "order"), [("forward", 1), ("central", 2), ("central4", 4)])
def test_truncation_error_falls_with_the_stated_order(method, order):
    u, v = np.array([0.3]), np.array([0.2])
    exact, _ = numerics.partials(egg.position, u, v, "complex", 1e-30)
    errors = [
        np.abs(numerics.partials(egg.position, u, v, method, h)[0] - exact).max()
        for h in (1e-2, 5e-3)
    ]
    assert errors[0] / errors[1] == pytest.approx(2**order, rel=0.15)
    assert numerics.METHODS[method].order == order
