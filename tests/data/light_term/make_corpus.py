"""Writes the grader's corpus (tests/gl/test_grade_corpus.py): for each mistake id, the
mistake put into each of three differently written correct functions (`BASES`), as
`mistakes/<id>.<base>.glsl`; the correct rewrites are the `correct/*.glsl` files, kept by
hand. Run it after changing a base or a mutation: `python tests/data/light_term/make_corpus.py`.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent

BASES = {
    # the formula written out, in one function
    "plain": """\
vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    vec3 L;
    float att = 1.0;
    if (light.position.w == 0.0) {
        L = normalize(light.position.xyz);
    } else {
        vec3 to_light = light.position.xyz - P;
        float d = length(to_light);
        L = to_light / d;
        att = 1.0 / (light.constant + light.linear * d + light.quadratic * d * d);
    }
    float spot = 1.0;
    if (light.cos_cutoff >= 0.0) {
        float c = dot(-L, light.spot_direction);
        if (c < light.cos_cutoff) {
            spot = 0.0;
        } else if (light.exponent > 0.0) {
            spot = pow(c, light.exponent);
        }
    }
    vec3 ambient = m.ka * light.ambient * spot;
    float nl = dot(N, L);
    vec3 diffuse = m.kd * light.diffuse * max(nl, 0.0);
    vec3 specular = vec3(0.0);
    if (nl > 0.0) {
        vec3 R = reflect(-L, N);
        specular = m.ks * light.specular * pow(max(dot(R, V), 0.0), m.shininess);
    }
    return ambient + att * spot * (diffuse + specular);
}
""",
    # helper functions, R by hand
    "helpers": """\
vec3 towards_light(Light light, vec3 P, out float d)
{
    if (light.position.w == 0.0) {
        d = 0.0;
        return light.position.xyz;
    }
    vec3 v = light.position.xyz - P;
    d = length(v);
    return normalize(v);
}

float attenuation_at(Light light, float d)
{
    if (light.position.w == 0.0) {
        return 1.0;
    }
    return 1.0 / (light.constant + d * (light.linear + d * light.quadratic));
}

float spot_at(Light light, vec3 L)
{
    if (light.cos_cutoff < 0.0) {
        return 1.0;
    }
    float c = dot(-L, light.spot_direction);
    if (c < light.cos_cutoff) {
        return 0.0;
    }
    return light.exponent == 0.0 ? 1.0 : pow(c, light.exponent);
}

vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    float d;
    vec3 L = towards_light(light, P, d);
    float att = attenuation_at(light, d);
    float spot = spot_at(light, L);
    float n_dot_l = dot(N, L);
    vec3 lit = vec3(0.0);
    if (n_dot_l > 0.0) {
        vec3 R = 2.0 * n_dot_l * N - L;
        float s = max(dot(R, V), 0.0);
        lit = m.kd * light.diffuse * n_dot_l + m.ks * light.specular * pow(s, m.shininess);
    }
    return spot * (m.ka * light.ambient + att * lit);
}
""",
    # another order: terms first, the factors last, an early return
    "terms-first": """\
vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    bool directional = light.position.w < 0.5;
    vec3 offset = light.position.xyz - P;
    float dist = directional ? 0.0 : sqrt(dot(offset, offset));
    vec3 L = directional ? light.position.xyz : offset / dist;
    float k = light.cos_cutoff < 0.0 ? 1.0 : dot(light.spot_direction, -L);
    float spot = 1.0;
    if (light.cos_cutoff >= 0.0) {
        spot = k >= light.cos_cutoff ? (light.exponent > 0.0 ? pow(k, light.exponent) : 1.0) : 0.0;
    }
    vec3 Ia = light.ambient * m.ka;
    float cos_theta = dot(L, N);
    if (cos_theta <= 0.0) {
        return Ia * spot;
    }
    float f = 1.0;
    if (!directional) {
        f = light.constant + light.linear * dist + light.quadratic * dist * dist;
        f = 1.0 / f;
    }
    vec3 R = reflect(-L, N);
    float rv = clamp(dot(V, R), 0.0, 1.0);
    vec3 Id = light.diffuse * m.kd * cos_theta;
    vec3 Is = light.specular * m.ks * pow(rv, m.shininess);
    return spot * Ia + spot * f * Id + spot * f * Is;
}
""",
}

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


def main() -> None:
    out = HERE / "mistakes"
    out.mkdir(exist_ok=True)
    for old in out.glob("*.glsl"):
        old.unlink()
    for (mistake, base), changes in MUTATIONS.items():
        text = BASES[base]
        for before, after in changes:
            if before not in text:
                raise SystemExit(f"{mistake}.{base}: {before!r} not in the base")
            text = text.replace(before, after, 1)
        if text == BASES[base]:
            raise SystemExit(f"{mistake}.{base}: no change")
        (out / f"{mistake}.{base}.glsl").write_text(f"// mistake: {mistake}\n{text}")
    correct = HERE / "correct"
    correct.mkdir(exist_ok=True)
    for base, text in BASES.items():
        (correct / f"{base}.glsl").write_text(text)


if __name__ == "__main__":
    main()
