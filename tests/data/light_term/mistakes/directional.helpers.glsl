// mistake: directional
vec3 towards_light(Light light, vec3 P, out float d)
{
    vec3 v = light.position.xyz - P;
    d = length(v);
    return normalize(v);
}

float attenuation_at(Light light, float d)
{
    if (light.position.w == 0.0) {
        return 1.0;
    }
    return 1.0 / (light.constant + d * (light.linear + d * light.quadratic));
}

float spot_at(Light light, vec3 L)
{
    if (light.cos_cutoff < 0.0) {
        return 1.0;
    }
    float c = dot(-L, light.spot_direction);
    if (c < light.cos_cutoff) {
        return 0.0;
    }
    return light.exponent == 0.0 ? 1.0 : pow(c, light.exponent);
}

vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    float d;
    vec3 L = towards_light(light, P, d);
    float att = attenuation_at(light, d);
    float spot = spot_at(light, L);
    float n_dot_l = dot(N, L);
    vec3 lit = vec3(0.0);
    if (n_dot_l > 0.0) {
        vec3 R = 2.0 * n_dot_l * N - L;
        float s = max(dot(R, V), 0.0);
        lit = m.kd * light.diffuse * n_dot_l + m.ks * light.specular * pow(s, m.shininess);
    }
    return spot * (m.ka * light.ambient + att * lit);
}
