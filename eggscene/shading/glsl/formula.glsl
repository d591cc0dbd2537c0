// The lighting formula, per channel, for one surface point p, every vector unit and in eye
// space (the eye at the origin looking down -z). The block between the FORMULA lines is the
// formula's text, written here only, above the code of its parts: eggscene reads it
// (eggscene/scene/formula.py) for docs/scene-format.md, the README, `eggscene explain` and
// the CPU reference (eggscene/cpu/formula.py), which evaluates the same formula in float64.
// Included after lights_pars (its Light) by lighting.glsl and lighting_function.glsl.
//
// FORMULA
//   I = ke + ka*Ga + sum over enabled lights [ ka*Ia*spot*(att if attenuate_ambient else 1)
//                    + att*spot * (kd*Id*max(N.L, 0) + ks*Is*max(S, 0)^n * [N.L > 0]) ]
//   att = 1 / (constant + linear*d + quadratic*d^2)
//   d = |position - p|   (a directional light: att = 1)
//   L = normalize(position - p), or a directional light's -direction   (GL's w = 0)
//   spot = 1 (point, directional, cutoff 180); 0 where -L.D < cos(cutoff); else (-L.D)^exponent
//   S = R.V, R = reflect(-L, N)   (model phong)      S = N.H, H = normalize(L + V)   (blinn)
//   V = normalize(-p)             (viewer local)     V = (0, 0, 1)                (infinite)
// FORMULA
//
// Lines of at most 95 characters after the "//   ".

#if NUM_LIGHTS > 0 && defined(USE_ATTENUATION)
// att, as the CPU reference's attenuation() (eggscene/cpu/formula.py) evaluates it. The
// smallest denominator used is MIN_ATTENUATION_DENOMINATOR (1e-6, #defined from
// eggscene.shading.constants): with constant = 0 and the light at the surface (d = 0) the formula's att is infinite; it is
// capped at 1e6 instead, which saturates to white. A directional light has attenuation
// (1, 0, 0) and d = 0: att = 1, as OpenGL's w = 0.
float attenuation(Light light, float d)  // d: the light-to-point distance, eye space
{
    // d * d overflows to +inf for d > ~1.8e19: the denominator is then +inf and att 0.
    float denominator = light.constant + light.linear * d + light.quadratic * d * d;
    return 1.0 / max(denominator, MIN_ATTENUATION_DENOMINATOR);
}
#endif

// The terms no light contributes (ke + ka*Ga), at the point p with the unit normal n (both
// eye space): the built-in formula and the student's function (lighting_function.glsl) add
// the lights' terms to them.
vec3 unlit(Material m, vec3 p, vec3 n)
{
    vec3 color = m.ka * u_global_ambient;
#if defined(USE_EMISSION)
    color += m.ke;
#endif
    return color;
}
