// The enabled point lights: exactly NUM_POINT_LIGHTS of them, positioned in eye space.
// Their world positions are moved by the view matrix only (on the CPU), so they stay put
// when an object spins or the camera moves.

#if NUM_POINT_LIGHTS > 0
uniform vec3 u_light_position[NUM_POINT_LIGHTS];  // eye space
uniform vec3 u_light_ambient[NUM_POINT_LIGHTS];   // Ia
uniform vec3 u_light_diffuse[NUM_POINT_LIGHTS];   // Id
#if defined(USE_SPECULAR)
uniform vec3 u_light_specular[NUM_POINT_LIGHTS];  // Is
#endif
#if defined(USE_ATTENUATION)
// (constant, linear, quadratic): att = 1 / (c + l d + q d^2)
uniform vec3 u_light_attenuation[NUM_POINT_LIGHTS];

// The smallest denominator used, MIN_ATTENUATION_DENOMINATOR (1e-6, #defined from
// eggscene.shading.constants): with constant = 0 and the light at the surface (d = 0) the
// formula's att is infinite; it is capped at 1e6 instead, which saturates to white.

float attenuation(vec3 k, float d)
{
    // d * d overflows to +inf for d > ~1.8e19: the denominator is then +inf and att 0.
    return 1.0 / max(k.x + k.y * d + k.z * d * d, MIN_ATTENUATION_DENOMINATOR);
}
#endif
#endif
