#version 330 core
// The vertex stage of the lit program. Positions and normals arrive in object space and are
// lit in eye space: per fragment (phong shading), here per vertex (gouraud) or once per
// triangle in the geometry stage (flat, which uses the positions only).

layout(location = 0) in vec3 a_position;  // object space
layout(location = 1) in vec3 a_normal;    // object space, unit (or zero: see safe_math)

uniform mat4 u_projection;     // eye -> clip space
#if defined(INSTANCED)
// One draw for many nodes of one mesh and material: each instance's matrices arrive as
// attributes (by columns: pyglet cannot introspect matrix attributes), under the uniforms'
// names so that main() is the same text either way.
layout(location = 2) in vec4 a_model_view_0;     // per instance, object -> eye space
layout(location = 3) in vec4 a_model_view_1;
layout(location = 4) in vec4 a_model_view_2;
layout(location = 5) in vec4 a_model_view_3;
layout(location = 6) in vec3 a_normal_matrix_0;  // per instance, as u_normal_matrix
layout(location = 7) in vec3 a_normal_matrix_1;
layout(location = 8) in vec3 a_normal_matrix_2;
#define u_model_view mat4(a_model_view_0, a_model_view_1, a_model_view_2, a_model_view_3)
#define u_normal_matrix mat3(a_normal_matrix_0, a_normal_matrix_1, a_normal_matrix_2)
#else
uniform mat4 u_model_view;     // object -> eye space
#if !defined(SHADING_FLAT)
uniform mat3 u_normal_matrix;  // inverse transpose of u_model_view's 3x3: normals to eye space
#endif
#endif

#if defined(SHADING_GOURAUD)
#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
out vec3 v_color;  // lit colour of this vertex, clamped as OpenGL clamps it
#if defined(TWO_SIDED)
out vec3 v_back_color;  // the same for the back face: -N and the back material
#endif
#else
out vec3 v_position;  // eye space: to the fragment stage (phong), the geometry stage (flat)
#if defined(SHADING_PHONG)
out vec3 v_normal;    // eye space, not normalised: the fragment stage normalises
#endif
#endif

void main()
{
    vec4 p = u_model_view * vec4(a_position, 1.0);  // eye space
    gl_Position = u_projection * p;                 // clip space
#if defined(SHADING_GOURAUD)
    vec3 n = safe_normalize(u_normal_matrix * a_normal);  // eye space
    v_color = shade(p.xyz, n, front_material());
#if defined(TWO_SIDED)
    v_back_color = shade(p.xyz, -n, back_material());
#endif
#if defined(EXPOSURE)
    v_color *= EXPOSURE;  // 2^output.exposure, before the clamp
#if defined(TWO_SIDED)
    v_back_color *= EXPOSURE;
#endif
#endif
#if defined(CLAMP_OUTPUT)
    v_color = clamp(v_color, 0.0, 1.0);  // per vertex, before interpolation, as OpenGL does
#if defined(TWO_SIDED)
    v_back_color = clamp(v_back_color, 0.0, 1.0);
#endif
#else
    // Unclamped (the float target): an inf would interpolate to NaN, and so can a colour near
    // FLOAT32_MAX beside a small one, since interpolation works with differences scaled by
    // the triangle's screen size. A vertex colour is kept at most GOURAUD_VERTEX_MAX (2^100,
    // 1.3e30): "beyond any colour", with 8 decades of room for the interpolation's
    // intermediates.
    v_color = min(v_color, vec3(GOURAUD_VERTEX_MAX));
#if defined(TWO_SIDED)
    v_back_color = min(v_back_color, vec3(GOURAUD_VERTEX_MAX));
#endif
#endif
#else
    v_position = p.xyz;
#if defined(SHADING_PHONG)
    v_normal = u_normal_matrix * a_normal;
#endif
#endif
}
