"""The scene format's lighting formula in float64, at given eye-space points, term by term.

Pure numpy, no GL. `shade` is the single source of truth that tests and tools compare against;
`eggscene.cpu.reference` rasterises scenes with it. The formula (`eggscene.scene.formula`),
per channel, with every vector a unit vector in eye space::

{FORMULA}
clamped to [0, 1]. The spot factor multiplies the light's ambient term too, always, as the
OpenGL 1.x specification (2.14.1: att * spot * (acm*acli + ...)); the attenuation only with
attenuate_ambient (lighting.glsl says the same). Lighting is one-sided: normals are used as
given, as OpenGL's default (with `lighting.two_sided` the caller lights a back face with -N
and the back material).

Each term is a field of `LightTerms` (one light's) or `UnlitTerms` (the rest), declared with
its `Term`: how it is moved into world space, written and named. `eggscene explain`'s text and
JSON and the window's panel read the terms off `TERMS` and `UNLIT`, so a new term is one field
here and its line of the sum.
"""

from __future__ import annotations

import dataclasses
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np

from eggscene.scene import MAX_LIGHTS, RGB, Attenuation, Light, Lighting, Material, Output
from eggscene.scene.formula import FORMULA
from eggscene.scene.output import SRGB_LINEAR_LIMIT, SRGB_SLOPE
from eggscene.shading import lights as light_table
from eggscene.shading import materials
from eggscene.shading.constants import MIN_ATTENUATION_DENOMINATOR

if __doc__:  # None under python -OO
    __doc__ = __doc__.replace("{FORMULA}\n", textwrap.indent(FORMULA, "    "))


@dataclass(frozen=True, eq=False)
class EyeLight:
    """A light as the shader sees it: its position (and axis) already in eye space.

    Attributes
    ----------
    position : (3,) float64, eye space; for a directional light (w = 0) the unit vector
        towards it
    ambient, diffuse, specular : RGB intensities Ia, Id, Is
    attenuation : the coefficients of att (`attenuation`)
    w : 1 for a point or spot light, 0 for a directional one (GL_POSITION's w)
    spot_direction : (3,) float64 unit, eye space, a spot's axis; None: no cone
    cutoff : the cone's half-angle in radians, pi for none
    exponent : spot = (-L.D)^exponent inside the cone
    """

    position: np.ndarray
    ambient: RGB
    diffuse: RGB
    specular: RGB
    attenuation: Attenuation
    w: float = 1.0
    spot_direction: np.ndarray | None = None
    cutoff: float = np.pi
    exponent: float = 0.0


def eye_lights(
    lights: Sequence[Light],
    view: np.ndarray,
    light_positions: Mapping[str, object] | None = None,
    time: float = 0.0,
) -> tuple[EyeLight, ...]:
    """The enabled `lights` at animation time `time` (moving orbits) moved into eye space by
    the world -> eye matrix `view` (4, 4), as the renderer moves them
    (`shading.lights.eye_geometry`); `light_positions` maps names to (3,) world positions
    that replace the lights' own (dragged orbits)."""
    out = []
    overrides = dict(light_positions or {})
    for light in lights:
        if not light.enabled:
            continue
        position, axis = light_table.eye_geometry(light, view, overrides.get(light.name),
                                                  time)  # fmt: skip
        spot = light.spot if light.type == "spot" else None
        out.append(
            EyeLight(
                position[:3],
                light.ambient,
                light.diffuse,
                light.specular,
                light.attenuation,
                w=float(position[3]),
                spot_direction=axis if spot is not None else None,
                cutoff=spot.cutoff if spot is not None else np.pi,
                exponent=spot.exponent if spot is not None else 0.0,
            )
        )
    if len(out) > MAX_LIGHTS:
        raise ValueError(f"{len(out)} enabled lights; at most {MAX_LIGHTS} are supported")
    return tuple(out)


@dataclass(frozen=True)
class Term:
    """How one term of the formula reads, declared with its field (`term`).

    Attributes
    ----------
    name : the field's name
    kind : 'vector' (unit, eye space; explained in world space, moved by the view's
        rotation), 'scalar' or 'colour' (RGB)
    symbol : how the formula writes it ('N.L'); a (phong, blinn) pair when the specular
        model changes it
    key : its key in `eggscene explain --json`, or a (phong, blinn) pair
    types : the light types it means something for (the spot factor: spot); None: all
    """

    name: str
    kind: str
    symbol: str | tuple[str, str]
    key: str | tuple[str, str]
    types: tuple[str, ...] | None = None

    def symbol_for(self, model: str) -> str:
        return _for_model(self.symbol, model)

    def key_for(self, model: str) -> str:
        return _for_model(self.key, model)

    def applies(self, light: Light) -> bool:
        return self.types is None or light.type in self.types


def _for_model(value: str | tuple[str, str], model: str) -> str:
    if isinstance(value, str):
        return value
    return value[0] if model == "phong" else value[1]


def term(kind: str, symbol: str | tuple[str, str], key: str | tuple[str, str] | None = None,
         types: tuple[str, ...] | None = None) -> Any:  # fmt: skip
    """A dataclass field that is a term of the formula (see `Term`; `key` defaults to the
    field's name)."""
    return field(metadata={"term": (kind, symbol, key, types)})


def terms_of(cls: type) -> tuple[Term, ...]:
    """The `Term` of each field of `cls` declared with `term`, in order."""
    out = []
    for f in dataclasses.fields(cls):
        if "term" in f.metadata:
            kind, symbol, key, types = f.metadata["term"]
            out.append(Term(f.name, kind, symbol, key or f.name, types))
    return tuple(out)


@dataclass(frozen=True, eq=False)
class LightTerms:
    """One light's part of the formula at N points; every vector unit, eye space.

    Attributes
    ----------
    to_light : (N, 3) L, towards the light
    distance : (N,) d, from the point to the light; 0 for a directional light (no distance)
    attenuation : (N,) att (`attenuation`), the shader's floor on the denominator included
    spot : (N,) the spot factor (1 without a cone)
    n_dot_l : (N,) N.L
    reflected : (N, 3) R = reflect(-L, N) (model phong) or H = unit(L + V) (blinn)
    s : (N,) R.V (phong) or N.H (blinn)
    specular_factor : (N,) max(S, 0)^n where N.L > 0, else 0
    ambient : (N, 3) ka*Ia*spot (times att with attenuate_ambient)
    diffuse : (N, 3) att*spot*kd*Id*max(N.L, 0)
    specular : (N, 3) att*spot*ks*Is*specular_factor
    """

    to_light: np.ndarray = term("vector", "L", key="L")
    distance: np.ndarray = term("scalar", "d")
    attenuation: np.ndarray = term("scalar", "att")
    spot: np.ndarray = term("scalar", "spot", types=("spot",))
    n_dot_l: np.ndarray = term("scalar", "N.L")
    reflected: np.ndarray = term("vector", ("R", "H"), key=("R", "H"))
    s: np.ndarray = term("scalar", ("R.V", "N.H"), key=("r_dot_v", "n_dot_h"))
    specular_factor: np.ndarray = term("scalar", ("(R.V)^n", "(N.H)^n"))
    ambient: np.ndarray = term("colour", "ambient")
    diffuse: np.ndarray = term("colour", "diffuse")
    specular: np.ndarray = term("colour", "specular")


TERMS = terms_of(LightTerms)
"""Each light's terms, in the order they are explained."""


@dataclass(frozen=True, eq=False)
class UnlitTerms:
    """The terms no light gives, (N, 3) at N points (one point: (3,)).

    Attributes
    ----------
    emission : ke
    global_ambient : ka*Ga
    """

    emission: np.ndarray = term("colour", "ke")
    global_ambient: np.ndarray = term("colour", "ka*Ga")


UNLIT = terms_of(UnlitTerms)
"""The terms of the sum besides the lights', in order."""


@dataclass(frozen=True, eq=False)
class Terms(UnlitTerms):
    """The formula at N points, term by term (`shade_terms`); eye space.

    Attributes
    ----------
    points : (N, 3) where it was evaluated
    normal : (N, 3) N, unit (zero where the given normal was zero)
    view : (N, 3) V, unit, towards the eye
    lights : one `LightTerms` per enabled light, in order
    unclamped : (N, 3) the sum of every term, before clamping
    emission, global_ambient : (N, 3) the `UnlitTerms`
    """

    points: np.ndarray
    normal: np.ndarray
    view: np.ndarray
    lights: tuple[LightTerms, ...]
    unclamped: np.ndarray

    @property
    def clamped(self) -> np.ndarray:
        """(N, 3) the sum clipped to [0, 1], as the framebuffer (and GL per vertex) does."""
        return np.clip(self.unclamped, 0.0, 1.0)


def shade(
    points_eye: np.ndarray,
    normals_eye: np.ndarray,
    material: Material,
    lights_eye: Sequence[EyeLight],
    lighting: Lighting,
    clamp: bool = True,
    scale: float = 1.0,
) -> np.ndarray:
    """Evaluate the lighting formula at points on a surface.

    Parameters
    ----------
    points_eye : (N, 3) float, surface points, eye space
    normals_eye : (N, 3) float, surface normals, eye space; normalised here (a zero normal
        gives no diffuse or specular light)
    material : ka, kd, ks, n and ke
    lights_eye : the enabled lights, eye space (see `eye_lights`)
    lighting : model, viewer, global ambient, attenuate_ambient, shininess limit
    clamp : clip the result to [0, 1], as the framebuffer (and OpenGL per vertex) does
    scale : 2^output.exposure, what the sum is multiplied by before the clamp

    Returns
    -------
    (N, 3) float64 RGB
    """
    terms = shade_terms(points_eye, normals_eye, material, lights_eye, lighting)
    exposed = terms.unclamped * scale if scale != 1.0 else terms.unclamped
    return np.clip(exposed, 0.0, 1.0) if clamp else exposed


def reflectances(material: Material, lighting: Lighting) -> SimpleNamespace:
    """The material as the shader's `struct Material` holds it (`shading.materials`), by
    its GLSL names, float64: ``m.ka`` (3,) ... and ``m.shininess``, the preset's limit
    applied."""
    limited = lighting.limited(material)
    return SimpleNamespace(**{
        m.name: np.asarray(m.value(limited), dtype=np.float64) for m in materials.MEMBERS
    })  # fmt: skip


def attenuation(a: Attenuation, d: np.ndarray) -> np.ndarray:
    """att (`scene.formula.attenuation`) at the distances `d` (N,), as `lights_pars.glsl`'s
    attenuation(): the denominator at least MIN_ATTENUATION_DENOMINATOR, so that with
    constant 0 and the light at the point att is 1e6, not inf (att * 0 is then 0, not NaN).
    A term whose coefficient is 0 is 0 at any distance (0 * d * d would be NaN once d * d is
    inf)."""
    d = np.asarray(d, dtype=np.float64)
    with np.errstate(over="ignore"):
        none = np.zeros_like(d)
        denominator = (a.constant + (a.linear * d if a.linear else none)
                       + (a.quadratic * d * d if a.quadratic else none))  # fmt: skip
    return 1.0 / np.maximum(denominator, MIN_ATTENUATION_DENOMINATOR)


def shade_terms(
    points_eye: np.ndarray,
    normals_eye: np.ndarray,
    material: Material,
    lights_eye: Sequence[EyeLight],
    lighting: Lighting,
) -> Terms:
    """The lighting formula at points on a surface, every term of it kept (see `shade`,
    which sums these; `eggscene explain` prints them)."""
    p = np.asarray(points_eye, dtype=np.float64).reshape(-1, 3)
    n = _normalize(np.asarray(normals_eye, dtype=np.float64).reshape(-1, 3))
    m = reflectances(material, lighting)

    if lighting.viewer == "local":
        v = _normalize(-p)
    elif lighting.viewer == "infinite":
        v = np.broadcast_to(np.array([0.0, 0.0, 1.0]), p.shape)
    else:
        raise ValueError(f"unknown viewer {lighting.viewer!r}; expected 'local' or 'infinite'")
    if lighting.model not in ("phong", "blinn"):
        raise ValueError(f"unknown model {lighting.model!r}; expected 'phong' or 'blinn'")

    global_ambient = m.ka * np.asarray(lighting.global_ambient, dtype=np.float64)
    color = np.broadcast_to(m.ke + global_ambient, p.shape).copy()
    terms = []
    for light in lights_eye:
        if light.w == 0:  # directional: the unit vector towards it, no distance
            l_dir = np.broadcast_to(np.asarray(light.position, dtype=np.float64), p.shape)
            d = np.zeros(len(p))
        else:
            to_light = np.asarray(light.position, dtype=np.float64) - p  # eye space
            d, l_dir = _direction_and_length(to_light)
        att = attenuation(light.attenuation, d)[:, None]
        spot = spot_factor(light, l_dir)[:, None]
        n_dot_l = np.einsum("ij,ij->i", n, l_dir)
        lit = (n_dot_l > 0)[:, None]
        if lighting.model == "phong":
            reflected = 2 * n_dot_l[:, None] * n - l_dir  # R = reflect(-L, N)
            s = np.einsum("ij,ij->i", reflected, v)
        else:
            reflected = _normalize(l_dir + v)  # H
            s = np.einsum("ij,ij->i", n, reflected)
        # 0^0 = 1: with n = 0 the specular factor is 1 wherever the light reaches (N.L > 0).
        spec = np.where(lit, np.power(np.maximum(s, 0.0)[:, None], m.shininess), 0.0)
        diffuse = np.maximum(n_dot_l, 0.0)[:, None]
        ambient = m.ka * np.asarray(light.ambient) * spot
        if lighting.attenuate_ambient:
            ambient = ambient * att
        diffuse_term = att * spot * (m.kd * np.asarray(light.diffuse) * diffuse)
        specular_term = att * spot * (m.ks * np.asarray(light.specular) * spec)
        color += ambient
        color += diffuse_term + specular_term
        terms.append(LightTerms(
            to_light=l_dir, distance=d, attenuation=att[:, 0], spot=spot[:, 0],
            n_dot_l=n_dot_l, reflected=reflected, s=s, specular_factor=spec[:, 0],
            ambient=np.broadcast_to(ambient, p.shape), diffuse=diffuse_term,
            specular=specular_term,
        ))  # fmt: skip
    return Terms(
        emission=np.broadcast_to(m.ke, p.shape),
        global_ambient=np.broadcast_to(global_ambient, p.shape),
        points=p, normal=n, view=v, lights=tuple(terms), unclamped=color,
    )  # fmt: skip


def spot_factor(light: EyeLight, l_dir: np.ndarray) -> np.ndarray:
    """(N,) OpenGL 1.x's spot factor at points whose unit (or zero) directions towards the
    light are `l_dir` (N, 3), eye space: 1 without a cone (cutoff pi); 0 where -L.D <
    cos(cutoff); else (-L.D)^exponent, 0^0 = 1."""
    if light.spot_direction is None or light.cutoff >= np.pi:
        return np.ones(len(l_dir))
    c = -(l_dir @ np.asarray(light.spot_direction, dtype=np.float64))  # -L.D
    inside = c >= np.cos(light.cutoff)
    # numpy's 0.0 ** 0 is 1, as OpenGL's; c >= cos(cutoff) >= 0 inside (cutoff <= 90)
    return np.where(inside, np.power(np.clip(c, 0.0, 1.0), light.exponent), 0.0)


def _direction_and_length(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(|v|, v / |v|) per row, without overflow: scaled by the largest component first, as
    the shader's `direction_and_length` (safe_math.glsl), so that a light 1e300 away is that
    far in the direction it is, not at an infinite distance with L = 0 (0 for v = 0)."""
    scale = np.max(np.abs(v), axis=1)
    safe = np.where(scale > 0, scale, 1.0)
    u = v / safe[:, None]
    length = np.linalg.norm(u, axis=1)
    with np.errstate(over="ignore"):
        d = scale * length
    return d, u / np.where(length > 0, length, 1.0)[:, None]


def _normalize(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(length > 0, length, 1.0)


def encode(output: Output, color: np.ndarray) -> np.ndarray:
    """`color` (..., 3) float, linear in [0, 1], as the picture stores it under
    `output.encoding`: itself, or IEC 61966-2-1 sRGB (`scene.output.srgb_encode`,
    elementwise), as `output_encoding.glsl` writes it."""
    c = np.asarray(color, dtype=np.float64)
    if output.encoding != "srgb":
        return c
    line = SRGB_SLOPE * c
    curve = 1.055 * np.power(np.maximum(c, 0.0), 1 / 2.4) - 0.055
    return np.where(c <= SRGB_LINEAR_LIMIT, line, curve)
