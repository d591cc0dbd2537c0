"""The mistakes the grader names: one table of ids (the issue's, the report's and
Gradescope's test names) and one of variants, each a change to the reference
(`grade.formula.term`) with the line a student reads."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mistake:
    """A class of mistake: its `id` and what it covers, for reports and Gradescope's tests."""

    id: str
    covers: str


MISTAKES = (
    Mistake("ambient", "the ka*Ia term missing or in other colours"),
    Mistake("ambient-attenuation", "the ambient term multiplied by att (the exercise's does "
            "not)"),
    Mistake("attenuation", "att missing, or not 1/(constant + linear d + quadratic d^2)"),
    Mistake("diffuse-facing", "the diffuse term where N.L < 0 (unclamped, abs)"),
    Mistake("diffuse-colour", "the diffuse term not kd*Id"),
    Mistake("specular-facing", "a highlight where N.L <= 0"),
    Mistake("specular-colour", "the specular term not ks*Is"),
    Mistake("reflection", "R wrong (R = 2(N.L)N - L)"),
    Mistake("model", "Blinn's N.H where Phong's R.V is graded, or the reverse"),
    Mistake("shininess", "the exponent n wrong or missing"),
    Mistake("light-vector", "L not unit, or reversed"),
    Mistake("directional", "a directional light taken for a point, or the reverse"),
    Mistake("spot", "the cone test, the spot exponent, or the spot factor's reach (ambient "
            "included)"),
    Mistake("nan", "NaN or infinity (pow of a negative base, a division by zero)"),
    Mistake("other", "a difference none of the above explains"),
)
IDS = tuple(m.id for m in MISTAKES)


@dataclass(frozen=True)
class Variant:
    """One change to the reference (`name`, as `grade.formula.term` knows it), the mistake
    class it belongs to and the line that tells the student what to fix."""

    name: str
    message: str

    @property
    def mistake(self) -> str:
        return self.name.split(":")[0]


# fmt: off
VARIANTS = (
    Variant("ambient:missing", "the ambient term ka*Ia is missing: add m.ka * light.ambient"),
    Variant("ambient:diffuse-light", "the ambient term uses the light's diffuse colour: it is "
            "m.ka * light.ambient"),
    Variant("ambient:kd", "the ambient term uses kd: it is m.ka * light.ambient"),
    Variant("ambient-attenuation:attenuated", "the ambient term is multiplied by att: in the "
            "exercise's formula only the diffuse and specular terms are attenuated"),
    Variant("attenuation:missing", "no attenuation: multiply the diffuse and specular terms by "
            "att = 1/(constant + linear*d + quadratic*d*d)"),
    Variant("attenuation:no-square", "att's quadratic coefficient multiplies d, not d*d"),
    Variant("attenuation:not-inverted", "att is the denominator itself: att = 1 / (constant + "
            "linear*d + quadratic*d*d)"),
    Variant("diffuse-facing:unclamped", "the diffuse term is negative where N.L < 0: use "
            "max(dot(N, L), 0.0)"),
    Variant("diffuse-facing:abs", "the diffuse term uses abs(N.L): a surface facing away from "
            "the light gets none, max(dot(N, L), 0.0)"),
    Variant("diffuse-colour:specular-light", "the diffuse term uses the light's specular "
            "colour: it is m.kd * light.diffuse"),
    Variant("diffuse-colour:no-kd", "the diffuse term lacks kd: it is m.kd * light.diffuse"),
    Variant("diffuse-colour:ka", "the diffuse term uses ka: it is m.kd * light.diffuse"),
    Variant("specular-facing:ungated", "a highlight where N.L <= 0: the specular term is 0 "
            "where the surface faces away from the light"),
    Variant("specular-colour:missing", "no specular term: add m.ks * light.specular * "
            "pow(max(S, 0.0), m.shininess) where N.L > 0"),
    Variant("specular-colour:diffuse-light", "the specular term uses the light's diffuse "
            "colour: it is m.ks * light.specular"),
    Variant("specular-colour:no-ks", "the specular term lacks ks: it is m.ks * light.specular"),
    Variant("specular-colour:kd", "the specular term uses kd: it is m.ks * light.specular"),
    Variant("reflection:reversed", "R points the wrong way: R = reflect(-L, N) = 2(N.L)N - L"),
    Variant("reflection:no-two", "R lacks the factor 2: R = 2(N.L)N - L"),
    Variant("reflection:swapped", "R has N and L swapped: R = 2(N.L)N - L"),
    Variant("model:other", "the other specular model: graded is {model} (R.V for phong, N.H "
            "for blinn)"),
    Variant("shininess:missing", "the specular factor is not raised to the shininess: "
            "pow(max(S, 0.0), m.shininess)"),
    Variant("shininess:halved", "the exponent is half the shininess: pow(S, m.shininess)"),
    Variant("shininess:doubled", "the exponent is twice the shininess: pow(S, m.shininess)"),
    Variant("light-vector:unnormalised", "L is not a unit vector: normalize(light.position.xyz "
            "- P)"),
    Variant("light-vector:reversed", "L points from the light to the point: it is "
            "light.position.xyz - P, towards the light"),
    Variant("light-vector:reversed-point", "a point light's L points from the light to the "
            "point: it is light.position.xyz - P, towards the light"),
    Variant("directional:as-point", "a directional light (position.w == 0) is taken for a "
            "point: its L is position.xyz itself, and it is not attenuated"),
    Variant("directional:point-as-directional", "point and spot lights are taken for "
            "directional ones: their L is normalize(position.xyz - P)"),
    Variant("directional:swapped", "the test of position.w is inverted: w == 0 is a "
            "directional light (L = position.xyz), w == 1 a point (L = normalize(position.xyz "
            "- P))"),
    Variant("spot:missing", "no spot factor: 0 outside the cone (-L.D < cos_cutoff), "
            "(-L.D)^exponent inside"),
    Variant("spot:test-reversed", "the cone test is reversed: a point is inside where -L.D >= "
            "cos_cutoff"),
    Variant("spot:no-exponent", "the spot exponent is ignored: inside the cone the factor is "
            "(-L.D)^exponent"),
    Variant("spot:ambient-unspotted", "the spot factor does not multiply the ambient term: a "
            "spot's ambient lights only its cone"),
)
# fmt: on
