"""Matrices match the OpenGL / GLU definitions they stand in for."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eggscene.geometry import transform


def test_look_at_puts_the_target_on_the_negative_z_axis():
    view = transform.look_at((0, 0, 20), (0, 0, 0), (0, 1, 0))
    assert (view @ [0, 0, 0, 1])[:3] == pytest.approx([0, 0, -20])
    view = transform.look_at((3, 4, 5), (1, 1, 1), (0, 1, 0))
    target = view @ [1, 1, 1, 1]
    assert target[:2] == pytest.approx([0, 0], abs=1e-12) and target[2] < 0


def test_perspective_maps_near_and_far_to_the_depth_range():
    p = transform.perspective(math.radians(90), 2.0, 1.0, 100.0)
    near = p @ [0, 0, -1, 1]
    far = p @ [0, 0, -100, 1]
    assert near[2] / near[3] == pytest.approx(-1) and far[2] / far[3] == pytest.approx(1)
    edge = p @ [2, 1, -1, 1]  # 90 degrees: y = -z at the top edge; aspect 2 doubles x
    assert edge[:2] / edge[3] == pytest.approx([1, 1])


def test_rotate_is_right_handed_like_glrotate():
    r = transform.rotate((0, 0, 1), math.pi / 2)
    assert (r @ [1, 0, 0, 1])[:3] == pytest.approx([0, 1, 0])
    assert np.allclose(r[:3, :3] @ r[:3, :3].T, np.eye(3))


@pytest.mark.parametrize("length", [1e-300, 1e-310, 1e300, 1.7e308])
def test_rotate_about_an_axis_of_any_length_turns_about_its_direction(length: float):
    # A rotation axis [1e-300, 0, 0] once normalised to NaN and the object vanished.
    expected = transform.rotate((0.6, 0.0, 0.8), 1.0)
    assert np.allclose(transform.rotate((0.6 * length, 0.0, 0.8 * length), 1.0), expected)


@pytest.mark.parametrize(
    ("eye", "up"),
    [((3e300, 4e300, 5e300), (0, 1, 0)), ((3, 4, 5), (0, 1e-300, 0)), ((3, 4, 5), (0, 1e300, 0))],
    ids=["far eye", "tiny up", "huge up"],
)
def test_look_at_turns_the_same_way_for_an_eye_or_up_of_any_length(eye: tuple, up: tuple):
    expected = transform.look_at((3, 4, 5), (0, 0, 0), (0, 1, 0))
    assert np.allclose(transform.look_at(eye, (0, 0, 0), up)[:3, :3], expected[:3, :3])


def test_look_at_from_an_eye_and_target_further_apart_than_a_float_holds_is_finite():
    view = transform.look_at((1.7e308, 0, 0), (-1.7e308, 0, 0), (0, 1, 0))
    assert np.all(np.isfinite(view))
    assert np.allclose(view[:3, :3], transform.look_at((1, 0, 0), (0, 0, 0), (0, 1, 0))[:3, :3])


def test_normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale():
    m = transform.scale((1, 4, 1)) @ transform.rotate((1, 1, 0), 0.7)
    tangent, normal = np.array([1.0, -1.0, 0.0]), np.array([1.0, 1.0, 0.0])
    t = m[:3, :3] @ tangent
    n = transform.normal_matrix(m) @ normal
    assert abs(t @ n) < 1e-12


def test_normal_matrix_is_c_contiguous_for_upload():
    m = transform.rotate((0, 1, 0), 0.5)
    assert transform.normal_matrix(m).flags.c_contiguous
