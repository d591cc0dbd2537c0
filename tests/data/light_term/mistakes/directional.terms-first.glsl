// mistake: directional
vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    bool directional = light.position.w > 0.5;
    vec3 offset = light.position.xyz - P;
    float dist = directional ? 0.0 : sqrt(dot(offset, offset));
    vec3 L = directional ? light.position.xyz : offset / dist;
    float k = light.cos_cutoff < 0.0 ? 1.0 : dot(light.spot_direction, -L);
    float spot = 1.0;
    if (light.cos_cutoff >= 0.0) {
        spot = k >= light.cos_cutoff ? (light.exponent > 0.0 ? pow(k, light.exponent) : 1.0) : 0.0;
    }
    vec3 Ia = light.ambient * m.ka;
    float cos_theta = dot(L, N);
    if (cos_theta <= 0.0) {
        return Ia * spot;
    }
    float f = 1.0;
    if (!directional) {
        f = light.constant + light.linear * dist + light.quadratic * dist * dist;
        f = 1.0 / f;
    }
    vec3 R = reflect(-L, N);
    float rv = clamp(dot(V, R), 0.0, 1.0);
    vec3 Id = light.diffuse * m.kd * cos_theta;
    vec3 Is = light.specular * m.ks * pow(rv, m.shininess);
    return spot * Ia + spot * f * Id + spot * f * Is;
}
