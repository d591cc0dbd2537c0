#version 330 core
// The fragment stage of the lit program: per-fragment lighting for phong shading; for
// gouraud shading the vertex colours interpolated, for flat shading the triangle's one
// colour (lit in lit_geometry).

#if defined(SHADING_GOURAUD)
in vec3 v_color;        // lit and clamped at the vertices
#elif defined(SHADING_FLAT)
flat in vec3 g_color;   // lit and clamped once per triangle, not interpolated
#else
#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
in vec3 v_position;  // eye space
in vec3 v_normal;    // eye space, interpolated, not unit
#endif

layout(location = 0) out vec4 frag_color;

void main()
{
#if defined(SHADING_GOURAUD)
    vec3 color = v_color;
#elif defined(SHADING_FLAT)
    vec3 color = g_color;
#else
    vec3 n = safe_normalize(v_normal);  // eye space
    vec3 color = shade(v_position, n);
#endif
#if defined(CLAMP_OUTPUT)
    color = clamp(color, 0.0, 1.0);
#endif
    frag_color = vec4(color, 1.0);
}
