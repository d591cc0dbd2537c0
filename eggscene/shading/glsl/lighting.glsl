// The exercise's lighting formula (SCENE_FORMAT.md), per channel, for one surface point:
//
//   I = ke + ka*Ga + sum over lights [ ka*Ia*(att if attenuate_ambient else 1)
//                    + att * (kd*Id*max(N.L, 0) + ks*Is*max(S, 0)^n * [N.L > 0]) ]
//   S = R.V, R = reflect(-L, N) (model phong)  or  S = N.H, H = normalize(L + V) (blinn)
//
// Every vector is in eye space: the eye at the origin looking down -z.
// Lighting is one-sided, as OpenGL's default: N is used as given, also on back faces, so a
// back face is lit as the front face at the same point would be.
// Cases that would give NaN, and what they give instead:
// - a zero normal N (zero-length vertex normal or an interpolated normal that cancels):
//   N.L = 0, so only the ambient terms and emission light the point;
// - a light exactly at the point (d = 0, L undefined): L = 0, so that light adds its ambient
//   term only (att is evaluated at d = 0);
// - shininess n = 0: the specular factor is 1 wherever N.L > 0 (0^0 = 1, as OpenGL);
// - a light inside a closed object: the outer surface faces away from it (N.L < 0), so it
//   adds its ambient term only;
// - colours as large as float32 allows (the renderer clips the file's values to FLOAT32_MAX):
//   a product can overflow to +inf, and inf * 0 (att = 0 for a far light, a specular
//   factor of 0, a light colour of 0) is NaN. So each light term multiplies its scalar
//   factor (att * N.L, att * the specular factor, or att: finite, in [0, 1e6]) into the
//   material colour first, caps that at FLOAT32_MAX, and only then multiplies by the light's
//   colour. Every factor is finite and >= 0, so each term, and the sum, is finite or +inf,
//   never NaN. The cap changes a value only where a material colour times its scalar factor
//   passes FLOAT32_MAX, so never for material colours up to FLOAT32_MAX / 1e6 ~ 3.4e32: for
//   those, each term and the sum are the formula's value in float32 arithmetic, +inf where
//   that value overflows float32 (gouraud then caps it at the vertex, lit_vertex).

vec3 shade(vec3 p, vec3 n)  // p: eye space point; n: eye space unit normal, or zero
{
    vec3 color = u_ka * u_global_ambient;
#if defined(USE_EMISSION)
    color += u_ke;
#endif
#if NUM_POINT_LIGHTS > 0
#if defined(USE_SPECULAR)
#if defined(VIEWER_INFINITE)
    const vec3 v = vec3(0.0, 0.0, 1.0);  // eye space: towards a viewer at infinity
#else
    vec3 v = safe_normalize(-p);         // eye space: towards the eye
#endif
#endif
    for (int i = 0; i < NUM_POINT_LIGHTS; ++i) {
        float d;                                                     // light to point distance
        vec3 l = direction_and_length(u_lights[i].position - p, d);  // eye space, unit or zero
#if defined(USE_ATTENUATION)
        float att = attenuation(u_lights[i], d);
#else
        const float att = 1.0;
#endif
#if defined(ATTENUATE_AMBIENT)
        color += capped(u_ka * att) * u_lights[i].ambient;
#else
        color += u_ka * u_lights[i].ambient;
#endif
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            color += capped(u_kd * (att * n_dot_l)) * u_lights[i].diffuse;
#if defined(USE_SPECULAR)
#if defined(SPECULAR_BLINN)
            float s = dot(n, safe_normalize(l + v));
#else
            float s = dot(reflect(-l, n), v);
#endif
            color += capped(u_ks * (att * specular_power(s, u_shininess))) * u_lights[i].specular;
#endif
        }
    }
#endif
    return color;
}
