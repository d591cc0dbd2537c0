"""The exercise's per-light term on the grader's inputs, and the same with one (or more) of a
student's typical mistakes put in: the candidates the diagnosis compares a student's values
with. Vectorised over inputs that each have their own light and material; with no mistake
it is `eggscene.cpu.formula`'s term (tests/unit/test_grade_formula.py holds it to that).
"""

from __future__ import annotations

from collections.abc import Collection

import numpy as np

from eggscene.grade.inputs import Inputs


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def _unit(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(length > 0, length, 1.0)


def term(x: Inputs, model: str = "phong", changes: Collection[str] = ()) -> np.ndarray:
    """light_term on each input, (N, 3) float64, unclamped; `changes` are variant names of
    `eggscene.grade.mistakes.VARIANTS` (the reference with those terms changed)."""
    # a mistaken variant overflows or divides by zero where the student's code would too
    with np.errstate(all="ignore"):
        return _term(x, model, changes)


def _term(x: Inputs, model: str, changes: Collection[str]) -> np.ndarray:
    on = set(changes).__contains__
    directional = x.position[:, 3] == 0
    if on("directional:as-point"):
        directional = np.zeros_like(directional)
    to_light = x.position[:, :3] - x.point
    d = np.linalg.norm(to_light, axis=1)
    l_dir = to_light if on("light-vector:unnormalised") else to_light / d[:, None]
    if on("directional:point-as-directional"):
        l_dir = _unit(x.position[:, :3])
        directional = np.ones_like(directional)
    if on("directional:swapped"):  # the w test inverted: each type taken for the other
        l_dir = np.where(directional[:, None], l_dir, x.position[:, :3])
        d = np.where(directional, d, 0.0)
    else:
        l_dir = np.where(directional[:, None], x.position[:, :3], l_dir)
        d = np.where(directional, 0.0, d)
    if on("light-vector:reversed"):
        l_dir = -l_dir
    elif on("light-vector:reversed-point"):
        l_dir = np.where(directional[:, None], l_dir, -l_dir)

    denominator = x.constant + x.linear * d + x.quadratic * d * d
    if on("attenuation:no-square"):
        denominator = x.constant + x.linear * d + x.quadratic * d
    att = 1.0 / denominator
    if on("attenuation:missing"):
        att = np.ones(len(x))
    if on("attenuation:not-inverted"):
        att = denominator

    spotted = x.cos_cutoff >= 0
    c = -_dot(l_dir, x.spot_direction)
    inside = c >= x.cos_cutoff
    if on("spot:test-reversed"):
        inside = ~inside
    power = np.where(x.exponent == 0, 1.0, np.power(np.maximum(c, 0.0), x.exponent))
    if on("spot:no-exponent"):
        power = np.ones(len(x))
    spot = np.where(spotted, np.where(inside, power, 0.0), 1.0)
    if on("spot:missing"):
        spot = np.ones(len(x))
    ambient_spot = np.ones(len(x)) if on("spot:ambient-unspotted") else spot

    n, v = x.normal, x.view
    n_dot_l = _dot(n, l_dir)
    lit = n_dot_l > 0
    if on("reflection:reversed"):
        r = l_dir - 2 * n_dot_l[:, None] * n
    elif on("reflection:no-two"):
        r = n_dot_l[:, None] * n - l_dir
    elif on("reflection:swapped"):
        r = 2 * n_dot_l[:, None] * l_dir - n
    else:
        r = 2 * n_dot_l[:, None] * n - l_dir
    blinn = (model == "blinn") != on("model:other")
    s = _dot(n, _unit(l_dir + v)) if blinn else _dot(r, v)
    shininess = x.shininess
    if on("shininess:missing"):
        shininess = np.ones(len(x))
    elif on("shininess:halved"):
        shininess = shininess / 2
    elif on("shininess:doubled"):
        shininess = shininess * 2
    factor = np.power(np.maximum(s, 0.0), shininess)
    if not on("specular-facing:ungated"):
        factor = np.where(lit, factor, 0.0)

    facing = np.maximum(n_dot_l, 0.0)
    if on("diffuse-facing:unclamped"):
        facing = n_dot_l
    elif on("diffuse-facing:abs"):
        facing = np.abs(n_dot_l)

    kd_id = x.kd * x.diffuse
    if on("diffuse-colour:specular-light"):
        kd_id = x.kd * x.specular
    elif on("diffuse-colour:no-kd"):
        kd_id = x.diffuse
    elif on("diffuse-colour:ka"):
        kd_id = x.ka * x.diffuse
    ks_is = x.ks * x.specular
    if on("specular-colour:diffuse-light"):
        ks_is = x.ks * x.diffuse
    elif on("specular-colour:no-ks"):
        ks_is = x.specular
    elif on("specular-colour:kd"):
        ks_is = x.kd * x.specular
    elif on("specular-colour:missing"):
        ks_is = np.zeros_like(ks_is)

    ambient = x.ka * x.ambient
    if on("ambient:missing"):
        ambient = np.zeros_like(ambient)
    elif on("ambient:diffuse-light"):
        ambient = x.ka * x.diffuse
    elif on("ambient:kd"):
        ambient = x.kd * x.ambient
    ambient = ambient * ambient_spot[:, None]
    if on("ambient-attenuation:attenuated"):
        ambient = ambient * att[:, None]
    scale = (att * spot)[:, None]
    return ambient + scale * (kd_id * facing[:, None] + ks_is * factor[:, None])
