#version 330 core
// The grader's probe (eggscene/gl/probe.py): the student's light_term evaluated once per
// point, one point per input, each drawn into its own pixel of a float framebuffer. The
// inputs come as vertex attributes, packed as eggscene/grade/inputs.py packs them.

#include <safe_math>
#include <material_pars>
#include <lights_pars>
#include <light_function>

layout(location = 0) in vec4 a_position;         // the light's, eye space; w = 0: directional
layout(location = 1) in vec4 a_ambient_constant;
layout(location = 2) in vec4 a_diffuse_linear;
layout(location = 3) in vec4 a_specular_quadratic;
layout(location = 4) in vec4 a_axis_cos_cutoff;  // spot_direction, cos_cutoff
layout(location = 5) in vec4 a_ka_exponent;
layout(location = 6) in vec4 a_kd_shininess;
layout(location = 7) in vec4 a_ks;
layout(location = 8) in vec4 a_ke;
layout(location = 9) in vec4 a_point;            // P, eye space
layout(location = 10) in vec4 a_normal;          // N, unit, eye space
layout(location = 11) in vec4 a_view;            // V, unit, eye space

uniform int u_width;  // pixels a row: input i goes to pixel (i % u_width, i / u_width)
uniform int u_height;

flat out vec3 v_value;

void main()
{
    Light light;
    light.position = a_position;
    light.ambient = a_ambient_constant.xyz;
    light.constant = a_ambient_constant.w;
    light.diffuse = a_diffuse_linear.xyz;
    light.linear = a_diffuse_linear.w;
    light.specular = a_specular_quadratic.xyz;
    light.quadratic = a_specular_quadratic.w;
    light.spot_direction = a_axis_cos_cutoff.xyz;
    light.cos_cutoff = a_axis_cos_cutoff.w;
    light.exponent = a_ka_exponent.w;
    Material m;
    m.ka = a_ka_exponent.xyz;
    m.kd = a_kd_shininess.xyz;
    m.shininess = a_kd_shininess.w;
    m.ks = a_ks.xyz;
    m.ke = a_ke.xyz;
    v_value = light_term(light, m, a_point.xyz, a_normal.xyz, a_view.xyz);
    vec2 pixel = vec2(gl_VertexID % u_width, gl_VertexID / u_width) + 0.5;
    gl_Position = vec4(pixel / vec2(u_width, u_height) * 2.0 - 1.0, 0.0, 1.0);
}
