"""Writes the grader's corpus (tests/gl/test_grade_corpus.py): for each mistake id, the
mistake put into each of three differently written correct functions (`BASE_NAMES`, read
from `correct/`), as `mistakes/<id>.<base>.glsl`; the correct rewrites are the
`correct/*.glsl` files, kept by hand. Run it after changing a base or a mutation:
`python tests/data/light_term/make_corpus.py`.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent

BASE_NAMES = ("plain", "helpers", "terms-first")
"""The correct functions the mistakes are put into, each `correct/<name>.glsl` (the formula
written out in one function; helper functions with R by hand; the terms first, the factors
last and an early return). They are the corpus's source, kept by hand with the other
correct rewrites."""


def bases(here: Path = HERE) -> dict[str, str]:
    """Each base's text, read from `correct/`."""
    return {name: (here / "correct" / f"{name}.glsl").read_text() for name in BASE_NAMES}


# (id, base) -> [(old, new)]: the mistake as a student writes it into that base
MUTATIONS = {
    ("ambient", "plain"): [("m.ka * light.ambient * spot;", "vec3(0.0);")],
    ("ambient", "helpers"): [("m.ka * light.ambient", "m.kd * light.ambient")],
    ("ambient", "terms-first"): [("light.ambient * m.ka", "light.diffuse * m.ka")],
    ("ambient-attenuation", "plain"): [("m.ka * light.ambient * spot;",
                                        "m.ka * light.ambient * spot * att;")],
    ("ambient-attenuation", "helpers"): [("spot * (m.ka * light.ambient + att * lit)",
                                          "spot * att * (m.ka * light.ambient + lit)")],
    ("ambient-attenuation", "terms-first"): [
        ("    if (cos_theta <= 0.0) {\n        return Ia * spot;\n    }\n", ""),
        ("    if (!directional) {", "    if (!directional) {"),
        ("    vec3 R = reflect", "    if (cos_theta <= 0.0) {\n        return f * Ia * spot;\n"
         "    }\n    vec3 R = reflect"),
        ("return spot * Ia + spot", "return spot * f * Ia + spot")],
    ("attenuation", "plain"): [("light.quadratic * d * d);", "light.quadratic * d);")],
    ("attenuation", "helpers"): [("    return 1.0 / (light.constant",
                                  "    return (light.constant")],
    ("attenuation", "terms-first"): [("return spot * Ia + spot * f * Id + spot * f * Is;",
                                      "return spot * Ia + spot * Id + spot * Is;")],
    ("diffuse-facing", "plain"): [("m.kd * light.diffuse * max(nl, 0.0)",
                                   "m.kd * light.diffuse * nl")],
    ("diffuse-facing", "helpers"): [
        ("    vec3 lit = vec3(0.0);", "    vec3 lit = m.kd * light.diffuse * abs(n_dot_l);"),
        ("lit = m.kd * light.diffuse * n_dot_l + m.ks", "lit += m.ks")],
    ("diffuse-facing", "terms-first"): [
        ("    if (cos_theta <= 0.0) {\n        return Ia * spot;\n    }\n", ""),
        ("vec3 Is = light.specular * m.ks * pow(rv, m.shininess);",
         "vec3 Is = cos_theta > 0.0 ? light.specular * m.ks * pow(rv, m.shininess) : vec3(0.0);")],
    ("diffuse-colour", "plain"): [("m.kd * light.diffuse", "m.kd * light.specular")],
    ("diffuse-colour", "helpers"): [("m.kd * light.diffuse * n_dot_l", "light.diffuse * n_dot_l")],
    ("diffuse-colour", "terms-first"): [("light.diffuse * m.kd", "light.diffuse * m.ka")],
    ("specular-facing", "plain"): [("    if (nl > 0.0) {\n        vec3 R",
                                    "    {\n        vec3 R")],
    ("specular-facing", "helpers"): [
        ("    vec3 lit = vec3(0.0);\n    if (n_dot_l > 0.0) {",
         "    vec3 lit = vec3(0.0);\n    {"),
        ("m.kd * light.diffuse * n_dot_l", "m.kd * light.diffuse * max(n_dot_l, 0.0)")],
    ("specular-facing", "terms-first"): [
        ("    if (cos_theta <= 0.0) {\n        return Ia * spot;\n    }\n", ""),
        ("vec3 Id = light.diffuse * m.kd * cos_theta;",
         "vec3 Id = light.diffuse * m.kd * max(cos_theta, 0.0);")],
    ("specular-colour", "plain"): [("m.ks * light.specular", "m.ks * light.diffuse")],
    ("specular-colour", "helpers"): [("m.ks * light.specular * pow", "light.specular * pow")],
    ("specular-colour", "terms-first"): [("light.specular * m.ks", "light.specular * m.kd")],
    ("reflection", "plain"): [("reflect(-L, N)", "reflect(L, N)")],
    ("reflection", "helpers"): [("2.0 * n_dot_l * N - L", "n_dot_l * N - L")],
    ("reflection", "terms-first"): [("reflect(-L, N)", "2.0 * dot(N, L) * L - N")],
    ("model", "plain"): [("vec3 R = reflect(-L, N);", "vec3 H = normalize(L + V);"),
                         ("dot(R, V)", "dot(N, H)")],
    ("model", "helpers"): [("vec3 R = 2.0 * n_dot_l * N - L;", "vec3 H = normalize(L + V);"),
                           ("dot(R, V)", "dot(N, H)")],
    ("model", "terms-first"): [("float rv = clamp(dot(V, R), 0.0, 1.0);",
                                "float rv = clamp(dot(N, normalize(L + V)), 0.0, 1.0);")],
    ("shininess", "plain"): [("pow(max(dot(R, V), 0.0), m.shininess)", "max(dot(R, V), 0.0)")],
    ("shininess", "helpers"): [("pow(s, m.shininess)", "pow(s, m.shininess / 2.0)")],
    ("shininess", "terms-first"): [("pow(rv, m.shininess)", "pow(rv, 2.0 * m.shininess)")],
    ("light-vector", "plain"): [("L = to_light / d;", "L = to_light;")],
    ("light-vector", "helpers"): [("    return normalize(v);", "    return v;")],
    ("light-vector", "terms-first"): [("offset / dist", "-offset / dist")],
    ("directional", "plain"): [("if (light.position.w == 0.0) {\n        L = normalize",
                                "if (light.position.w == 2.0) {\n        L = normalize")],
    ("directional", "helpers"): [
        ("    if (light.position.w == 0.0) {\n        d = 0.0;\n        return light.position.xyz;"
         "\n    }\n", "")],
    ("directional", "terms-first"): [("bool directional = light.position.w < 0.5;",
                                      "bool directional = light.position.w > 0.5;")],
    ("spot", "plain"): [("if (c < light.cos_cutoff) {", "if (c > light.cos_cutoff) {")],
    ("spot", "helpers"): [("return light.exponent == 0.0 ? 1.0 : pow(c, light.exponent);",
                           "return 1.0;")],
    ("spot", "terms-first"): [("return spot * Ia + spot", "return Ia + spot"),
                              ("return Ia * spot;", "return Ia;")],
    ("nan", "plain"): [("pow(max(dot(R, V), 0.0), m.shininess)", "pow(dot(R, V), m.shininess)")],
    ("nan", "helpers"): [("float s = max(dot(R, V), 0.0);", "float s = dot(R, V);")],
    ("nan", "terms-first"): [("float rv = clamp(dot(V, R), 0.0, 1.0);", "float rv = dot(V, R);")],
}


def mistakes(here: Path = HERE) -> dict[str, str]:
    """Each mistake file's name and text: the mutation applied to its base."""
    texts = bases(here)
    out = {}
    for (mistake, base), changes in MUTATIONS.items():
        text = texts[base]
        for before, after in changes:
            if before not in text:
                raise SystemExit(f"{mistake}.{base}: {before!r} not in the base")
            text = text.replace(before, after, 1)
        if text == texts[base]:
            raise SystemExit(f"{mistake}.{base}: no change")
        out[f"{mistake}.{base}.glsl"] = f"// mistake: {mistake}\n{text}"
    return out


def main() -> None:
    out = HERE / "mistakes"
    out.mkdir(exist_ok=True)
    for old in out.glob("*.glsl"):
        old.unlink()
    for name, text in mistakes().items():
        (out / name).write_text(text)


if __name__ == "__main__":
    main()
