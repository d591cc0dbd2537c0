// shade(): the lighting formula at one point (its text and parts: formula.glsl).
#include <formula>
//
// A directional light (w = 0) has the unit vector towards it, position.xyz, as L; the spot
// factor is lights_pars' spot_factor, the attenuation formula.glsl's attenuation().
//
// The spot factor multiplies the light's ambient term too, always, as the OpenGL 1.x
// specification writes it (section 2.14.1: att_i * spot_i * (acm*acli + ...)): a spot's own
// ambient lights only its cone. The attenuation multiplies it only with attenuate_ambient
// (the exercise's formula does not; OpenGL, the fixed-function preset, does).
//
// Lighting is one-sided by default, as OpenGL's: N is used as given, also on back faces. With
// TWO_SIDED the caller lights a back face (gl_FrontFacing false: wound clockwise on screen,
// as glFrontFace decides it) with -N and the back material, as GL_LIGHT_MODEL_TWO_SIDE.
// Cases that would give NaN, and what they give instead:
// - a zero normal N (zero-length vertex normal or an interpolated normal that cancels):
//   N.L = 0, so only the ambient terms and emission light the point;
// - a light exactly at the point (d = 0, L undefined): L = 0, so that light adds its ambient
//   term only (att is evaluated at d = 0; a spot there adds nothing: -L.D = 0 is outside
//   every cone);
// - shininess n = 0: the specular factor is 1 wherever N.L > 0 (max(S, 0)^0 with 0^0 = 1;
//   Mesa's fixed function gives 0 where N.H <= 0: the one difference its tests found); spot
//   exponent 0: the spot factor is 1 inside the cone, also where -L.D = 0;
// - a light inside a closed object: the outer surface faces away from it (N.L < 0), so it
//   adds its ambient term only;
// - colours as large as float32 allows (the renderer clips the file's values to FLOAT32_MAX):
//   a product can overflow to +inf, and inf * 0 (att = 0 for a far light, a specular
//   factor of 0, a light colour of 0) is NaN. So each light term multiplies its scalar
//   factor (att * spot * N.L, att * spot * the specular factor, or att * spot: finite, in
//   [0, 1e6]) into the material colour first, caps that at FLOAT32_MAX, and only then
//   multiplies by the light's colour. Every factor is finite and >= 0, so each term, and the
//   sum, is finite or +inf, never NaN. The cap changes a value only where a material colour
//   times its scalar factor passes FLOAT32_MAX, so never for material colours up to
//   FLOAT32_MAX / 1e6 ~ 3.4e32: for those, each term and the sum are the formula's value in
//   float32 arithmetic, +inf where that value overflows float32 (gouraud then caps it at the
//   vertex, lit_vertex).
//
// That last case needs WIDE_RANGE, which the program has only for scenes that may come near
// it (ProgramKey.wide_range: a colour above 1e12, a position or far plane beyond 1e12, a
// near plane below 1e-11; or, each frame, a light-to-point distance that may pass 1e18).
// Elsewhere no product of the formula can overflow (colours <= 1e12, att <= 1e6: each term
// <= 1e30), so the caps would never act and are left out, and each light's term is summed
// as att * (N.L * (kd * Id) + S^n * (ks * Is)), about 8 % of an 8-light frame cheaper on
// llvmpipe than the guarded order (a product of two uniforms is the same for every fragment;
// tools.bench --only guards).

vec3 shade(vec3 p, vec3 n, Material m)  // p: eye space point; n: eye space unit normal, or 0
{
    vec3 color = unlit(m, p, n);
#if NUM_LIGHTS > 0
#if defined(USE_SPECULAR)
#if defined(VIEWER_INFINITE)
    const vec3 v = vec3(0.0, 0.0, 1.0);  // eye space: towards a viewer at infinity
#else
    vec3 v = safe_normalize(-p);         // eye space: towards the eye
#endif
#endif
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        float d;  // light to point distance (0 for a directional light)
        vec3 l;   // eye space, unit or zero: towards the light
#if defined(USE_DIRECTIONAL)
        if (u_lights[i].position.w == 0.0) {
            l = u_lights[i].position.xyz;  // unit, moved by the view's rotation on the CPU
            d = 0.0;
        } else {
            l = light_direction_and_length(u_lights[i].position.xyz - p, d);
        }
#else
        l = light_direction_and_length(u_lights[i].position.xyz - p, d);
#endif
#if defined(USE_ATTENUATION)
        float att = attenuation(u_lights[i], d);
#else
        float att = 1.0;
#endif
#if defined(ATTENUATE_AMBIENT)
        float ambient_att = att;
#else
        float ambient_att = 1.0;
#endif
#if defined(USE_SPOT)
        float spot = spot_factor(u_lights[i], l);
        att *= spot;
        ambient_att *= spot;
#endif
#if defined(WIDE_RANGE)
        color += capped(m.ka * ambient_att) * u_lights[i].ambient;
#else
        color += ambient_att * (m.ka * u_lights[i].ambient);
#endif
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
#if defined(USE_SPECULAR)
#if defined(SPECULAR_BLINN)
            float s = dot(n, safe_normalize(l + v));
#else
            float s = dot(reflect(-l, n), v);
#endif
            float specular = specular_power(s, m.shininess);
#endif
#if defined(WIDE_RANGE)
            color += capped(m.kd * (att * n_dot_l)) * u_lights[i].diffuse;
#if defined(USE_SPECULAR)
            color += capped(m.ks * (att * specular)) * u_lights[i].specular;
#endif
#elif defined(USE_SPECULAR)
            color += att * (n_dot_l * (m.kd * u_lights[i].diffuse)
                            + specular * (m.ks * u_lights[i].specular));
#else
            color += att * (n_dot_l * (m.kd * u_lights[i].diffuse));
#endif
        }
    }
#endif
    return color;
}
