// A correct light_term: the exercise's formula, one light (both specular models, for the
// tests that draw either).
vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)
{
    vec3 L;
    float att = 1.0;
    if (light.position.w == 0.0) {
        L = normalize(light.position.xyz);
    } else {
        vec3 to_light = light.position.xyz - P;
        float d = length(to_light);
        L = to_light / d;
        att = 1.0 / (light.constant + light.linear * d + light.quadratic * d * d);
    }
    float spot = 1.0;
    if (light.cos_cutoff >= 0.0) {
        float c = dot(-L, light.spot_direction);
        spot = c < light.cos_cutoff ? 0.0 : (light.exponent == 0.0 ? 1.0 : pow(c, light.exponent));
    }
    vec3 color = m.ka * light.ambient * spot;
    float nl = dot(N, L);
    if (nl > 0.0) {
#if defined(SPECULAR_BLINN)
        float s = max(dot(N, normalize(L + V)), 0.0);  // the test draws blinn scenes too
#else
        vec3 R = reflect(-L, N);
        float s = max(dot(R, V), 0.0);
#endif
        float sp = m.shininess == 0.0 ? 1.0 : pow(s, m.shininess);
        color += att * spot * (m.kd * light.diffuse * nl + m.ks * light.specular * sp);
    }
    return color;
}
