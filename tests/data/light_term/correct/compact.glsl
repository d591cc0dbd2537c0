// Correct, written tersely: inversesqrt, step and mix instead of branches.
vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    float w = light.position.w;
    vec3 v = light.position.xyz - P * w;  // w = 0: the direction itself
    float d2 = dot(v, v) * w;
    vec3 L = v * inversesqrt(dot(v, v));
    float d = sqrt(d2);
    float att = mix(1.0, 1.0 / (light.constant + light.linear * d + light.quadratic * d2), w);
    float c = dot(-L, light.spot_direction);
    float cone = light.cos_cutoff < 0.0 ? 1.0
               : step(light.cos_cutoff, c) * (light.exponent > 0.0 ? pow(max(c, 0.0), light.exponent) : 1.0);
    float nl = dot(N, L);
    float facing = step(0.0, nl) * float(nl != 0.0);
    float s = pow(max(dot(reflect(-L, N), V), 0.0), m.shininess);
    return cone * (m.ka * light.ambient
                   + att * (max(nl, 0.0) * m.kd * light.diffuse + facing * s * m.ks * light.specular));
}
