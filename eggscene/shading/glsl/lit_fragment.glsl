#version 330 core
// The fragment stage of the lit program: per-fragment lighting for phong shading; for
// gouraud shading the vertex colours interpolated, for flat shading the triangle's one
// colour (lit in lit_geometry). With TWO_SIDED a back face (gl_FrontFacing false: clockwise
// on screen, as glFrontFace decides it) takes its back colour, lit with -N and the back
// material, as GL_LIGHT_MODEL_TWO_SIDE.

#if defined(SHADING_GOURAUD)
in vec3 v_color;        // lit and clamped at the vertices
#if defined(TWO_SIDED)
in vec3 v_back_color;   // the same, for the back face
#endif
#elif defined(SHADING_FLAT)
flat in vec3 g_color;   // lit and clamped once per triangle, not interpolated
#if defined(TWO_SIDED)
flat in vec3 g_back_color;
#endif
#else
#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
in vec3 v_position;  // eye space
in vec3 v_normal;    // eye space, interpolated, not unit
#endif
#if defined(OUTPUT_SRGB)
#include <output_encoding>
#endif

layout(location = 0) out vec4 frag_color;

void main()
{
#if defined(SHADING_GOURAUD) && defined(TWO_SIDED)
    vec3 color = gl_FrontFacing ? v_color : v_back_color;
#elif defined(SHADING_GOURAUD)
    vec3 color = v_color;
#elif defined(SHADING_FLAT) && defined(TWO_SIDED)
    vec3 color = gl_FrontFacing ? g_color : g_back_color;
#elif defined(SHADING_FLAT)
    vec3 color = g_color;
#else
    vec3 n = safe_normalize(v_normal);  // eye space
#if defined(TWO_SIDED)
    vec3 color = gl_FrontFacing ? shade(v_position, n, front_material())
                                : shade(v_position, -n, back_material());
#else
    vec3 color = shade(v_position, n, front_material());
#endif
#if defined(EXPOSURE)
    color *= EXPOSURE;  // 2^output.exposure, before the clamp
#endif
#endif
#if defined(CLAMP_OUTPUT)
    color = clamp(color, 0.0, 1.0);
#endif
#if defined(OUTPUT_SRGB)
    color = srgb_encode(color);  // after interpolation, as an sRGB framebuffer encodes
#endif
    frag_color = vec4(color, 1.0);
}
