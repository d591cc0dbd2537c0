#version 330 core
// The fragment stage of the lit program: per-fragment lighting for phong and flat shading,
// interpolation of the vertex colours for gouraud shading.

#if defined(SHADING_GOURAUD)
in vec3 v_color;  // lit and clamped at the vertices
#else
#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
in vec3 v_position;  // eye space
#if defined(SHADING_PHONG)
in vec3 v_normal;    // eye space, interpolated, not unit
#else
#include <flat_normal>
#endif
#endif

layout(location = 0) out vec4 frag_color;

void main()
{
#if defined(SHADING_GOURAUD)
    vec3 color = v_color;
#else
#if defined(SHADING_PHONG)
    vec3 n = safe_normalize(v_normal);        // eye space
#else
    vec3 n = flat_normal(v_position);         // eye space
#endif
    vec3 color = shade(v_position, n);
#endif
#if defined(CLAMP_OUTPUT)
    color = clamp(color, 0.0, 1.0);
#endif
    frag_color = vec4(color, 1.0);
}
