// The enabled lights: exactly NUM_LIGHTS of them, in eye space. Their world positions
// (and a directional light's direction, a spot's axis) are moved by the view matrix only (on
// the CPU), so they stay put when an object spins or the camera moves. Each is a Light of
// u_lights, whose fields are generated from the table in eggscene/shading/lights.py, under the
// scene's names.

#if NUM_LIGHTS > 0
#include <light_uniforms>

#if defined(USE_SPOT)
// OpenGL 1.x's spot factor: 1 for cutoff 180 (uploaded as cos = -1; the other cutoffs are
// 0..90, cos >= 0), 0 outside the cone (-L.D < cos(cutoff)), else (-L.D)^exponent, with
// 0^0 = 1 as OpenGL (GLSL's pow(0, 0) is undefined). A point or directional light in a
// program with a spot has cutoff 180. A spot at the point (L = 0) has -L.D = 0: outside
// every cone (cos(90 degrees) is 6e-17 > 0), so it lights the point with nothing. (Mesa's
// fixed function tests -L.D > cos(cutoff); the two differ only on the cone's exact edge.)
float spot_factor(Light light, vec3 l)  // l: eye space, unit (or zero), towards the light
{
    if (light.cos_cutoff < 0.0) {
        return 1.0;
    }
    float c = dot(-l, light.spot_direction);  // the cosine of the angle off the axis
    if (c < light.cos_cutoff) {
        return 0.0;
    }
    if (light.exponent == 0.0) {
        return 1.0;
    }
    // c >= cos_cutoff >= 0; min: unit vectors' dot can round to 1 + an ulp
    return pow(min(c, 1.0), light.exponent);
}
#endif
#endif
