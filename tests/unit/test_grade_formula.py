"""The grader's vectorised term (`grade.formula`) is the CPU reference's, and each of its
mistaken variants differs from it on the grader's inputs (else it could name nothing)."""

from __future__ import annotations

import numpy as np
import pytest

from eggscene.cpu.formula import EyeLight, shade_terms
from eggscene.grade.formula import term
from eggscene.grade.inputs import TYPES, random_inputs
from eggscene.grade.mistakes import IDS, VARIANTS
from eggscene.scene import Attenuation, Lighting, Material

INPUTS = random_inputs(2048)


def _reference_one(i: int, model: str) -> np.ndarray:
    x = INPUTS
    spot = TYPES[x.kind[i]] == "spot"
    light = EyeLight(
        x.position[i, :3], tuple(x.ambient[i]), tuple(x.diffuse[i]), tuple(x.specular[i]),
        Attenuation(x.constant[i], x.linear[i], x.quadratic[i]), w=float(x.position[i, 3]),
        spot_direction=x.spot_direction[i] if spot else None,
        cutoff=float(np.arccos(x.cos_cutoff[i])) if spot else np.pi,
        exponent=float(x.exponent[i]),
    )  # fmt: skip
    material = Material(ambient=tuple(x.ka[i]), diffuse=tuple(x.kd[i]),
                        specular=tuple(x.ks[i]), shininess=float(x.shininess[i]))  # fmt: skip
    infinite = np.array_equal(x.view[i], [0.0, 0.0, 1.0])
    lighting = Lighting(model=model, viewer="infinite" if infinite else "local")
    terms = shade_terms(x.point[i : i + 1], x.normal[i : i + 1], material, [light], lighting)
    part = terms.lights[0]
    return (part.ambient + part.diffuse + part.specular)[0]


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_without_a_change_it_is_the_cpu_reference(model):
    ours = term(INPUTS, model)
    for i in range(0, len(INPUTS), 7):
        # N is float32, unit to 1e-7, and raised to n: rtol 1e-5
        np.testing.assert_allclose(ours[i], _reference_one(i, model), rtol=1e-5, atol=1e-9)


def test_the_inputs_cover_every_light_type_both_sides_grazing_and_cones():
    x = INPUTS
    to_light = x.position[:, :3] - x.point
    unit = to_light / np.linalg.norm(to_light, axis=1)[:, None]
    l_dir = np.where((x.position[:, 3] == 0)[:, None], x.position[:, :3], unit)
    n_dot_l = np.einsum("ij,ij->i", x.normal, l_dir)
    assert set(np.unique(x.kind)) == {0, 1, 2}
    assert (n_dot_l < 0).mean() > 0.2 and (n_dot_l > 0).mean() > 0.2
    assert (np.abs(n_dot_l) < 0.03).mean() > 0.05  # grazing
    spots = x.kind == 2
    to_point = x.point - x.position[:, :3]
    c = np.einsum("ij,ij->i", to_point / np.linalg.norm(to_point, axis=1)[:, None],
                  x.spot_direction)
    inside = c >= x.cos_cutoff
    assert 0.3 < inside[spots].mean() < 0.7
    assert (x.shininess >= 1).all()  # no pow(0, 0)


@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: v.name)
def test_every_variant_changes_the_term_and_names_a_known_id(variant):
    assert variant.mistake in IDS
    with np.errstate(all="ignore"):
        changed = term(INPUTS, "phong", [variant.name])
    reference = term(INPUTS, "phong")
    differs = ~np.isclose(changed, reference, rtol=1e-3, atol=1e-3).all(axis=1)
    assert differs.mean() > 0.01
