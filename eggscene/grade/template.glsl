// light_term: one light's whole contribution to the colour of a point, before clamping.
// eggscene adds ke + ka * global_ambient, sums light_term over the enabled lights and clamps
// the sum to [0, 1]. GLSL 3.30, no #version, no uniforms of your own.
//
// Every vector is in eye space (the eye at the origin, looking down -z).
//   P  the point being lit
//   N  its unit normal (already flipped on a back face with two_sided)
//   V  the unit vector from P towards the eye ((0, 0, 1) with an infinite viewer)
//
// struct Light {
//     vec4  position;        // w = 1: a point or spot light at xyz;
//                            // w = 0: a directional light, xyz the unit vector towards it
//     vec3  ambient;         // Ia
//     vec3  diffuse;         // Id
//     vec3  specular;        // Is
//     float constant;        // att = 1 / (constant + linear * d + quadratic * d * d)
//     float linear;
//     float quadratic;
//     vec3  spot_direction;  // D, the cone's axis, unit
//     float cos_cutoff;      // cos(cutoff); negative: no cone (cutoff 180)
//     float exponent;        // inside the cone the spot factor is (-L.D)^exponent
// };
// struct Material {
//     vec3  ka, kd, ks, ke;  // ambient, diffuse, specular reflectance; emission
//     float shininess;       // n
// };
//
// The exercise's formula, per light:
//   ka*Ia*spot + att*spot * (kd*Id*max(N.L, 0) + ks*Is*max(R.V, 0)^n)   (specular only where N.L > 0)
// with L the unit vector towards the light and R = reflect(-L, N).
// GLSL's pow(x, y) is undefined for x < 0, and for x = 0 with y <= 0.

vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    vec3 L = normalize(light.position.xyz - P);  // TODO: a directional light (w = 0)
    float n_dot_l = max(dot(N, L), 0.0);
    // TODO: attenuation, the spot's cone, the specular term
    return m.ka * light.ambient + m.kd * light.diffuse * n_dot_l;
}
