#version 330 core
// The geometry stage of the lit program, in the flat-shading program only: flat shading is
// one colour per triangle, so each triangle is lit once, at its centroid with its face
// normal, and the colour is handed to all three corners without interpolation.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <lighting>
#include <face_normal>

// object -> eye space; in an instanced draw any instance's, only its determinant's sign is
// read here and the renderer batches only instances that agree on it
uniform mat4 u_model_view;

in vec3 v_position[];   // eye space, the corners in the mesh's winding order
flat out vec3 g_color;  // the triangle's lit colour, clamped as the framebuffer would
#if defined(TWO_SIDED)
flat out vec3 g_back_color;  // the same for its back face (-N, the back material)
#endif

void main()
{
    vec3 a = v_position[0], b = v_position[1], c = v_position[2];  // eye space
    vec3 n = face_normal(a, b, c);                                // eye space
    // A mirroring model-view (negative scale) reverses the winding in eye space: the
    // outward normal is then the other one (the renderer flips glFrontFace for culling).
    if (determinant(mat3(u_model_view)) < 0.0) {
        n = -n;
    }
    vec3 color = shade((a + b + c) / 3.0, n, front_material());  // at the centroid, eye space
#if defined(TWO_SIDED)
    vec3 back_color = shade((a + b + c) / 3.0, -n, back_material());
#endif
#if defined(EXPOSURE)
    color *= EXPOSURE;  // 2^output.exposure, before the clamp
#if defined(TWO_SIDED)
    back_color *= EXPOSURE;
#endif
#endif
#if defined(CLAMP_OUTPUT)
    color = clamp(color, 0.0, 1.0);
#if defined(TWO_SIDED)
    back_color = clamp(back_color, 0.0, 1.0);
#endif
#endif
    for (int i = 0; i < 3; ++i) {  // the same winding out as in, so culling is unchanged
        gl_Position = gl_in[i].gl_Position;  // clip space
        g_color = color;
#if defined(TWO_SIDED)
        g_back_color = back_color;
#endif
        EmitVertex();
    }
    EndPrimitive();
}
