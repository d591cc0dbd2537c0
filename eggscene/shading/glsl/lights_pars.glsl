// The enabled point lights: exactly NUM_POINT_LIGHTS of them, positioned in eye space.
// Their world positions are moved by the view matrix only (on the CPU), so they stay put
// when an object spins or the camera moves. Each is a Light of u_lights, whose fields are
// generated from the table in eggscene/shading/lights.py, under the scene's names.

#if NUM_POINT_LIGHTS > 0
#include <light_uniforms>

#if defined(USE_ATTENUATION)
// The smallest denominator used, MIN_ATTENUATION_DENOMINATOR (1e-6, #defined from
// eggscene.shading.constants): with constant = 0 and the light at the surface (d = 0) the
// formula's att is infinite; it is capped at 1e6 instead, which saturates to white.
float attenuation(Light light, float d)  // d: the light-to-point distance, eye space
{
    // d * d overflows to +inf for d > ~1.8e19: the denominator is then +inf and att 0.
    float denominator = light.constant + light.linear * d + light.quadratic * d * d;
    return 1.0 / max(denominator, MIN_ATTENUATION_DENOMINATOR);
}
#endif
#endif
