// The lighting formula with the student's per-light term (lighting.function): included in
// place of `lighting` by a program whose key has a function (ProgramKey.function), in every
// stage that lights (phong's fragment, gouraud's vertex, flat's geometry stage).
//
//   I = ke + ka*Ga + sum over enabled lights light_term(light, m, P, N, V)
//
// and the caller clamps, as with the built-in formula (lighting.glsl). Every member of
// Light and Material exists (the key turns them all on), zero or neutral where the scene has
// none: a point light has cos_cutoff = -1, attenuation (1, 0, 0); a material without
// emission has ke = 0. The student's file follows, its lines numbered as in the file.

#include <formula>
#include <light_function>

vec3 shade(vec3 p, vec3 n, Material m)  // p: eye space point; n: eye space unit normal, or 0
{
    vec3 color = unlit(m, p, n);
#if defined(VIEWER_INFINITE)
    const vec3 v = vec3(0.0, 0.0, 1.0);  // eye space: towards a viewer at infinity
#else
    vec3 v = safe_normalize(-p);         // eye space: towards the eye
#endif
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        color += light_term(u_lights[i], m, p, n, v);
    }
    return color;
}
