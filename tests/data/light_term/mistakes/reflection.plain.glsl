// mistake: reflection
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
        if (c < light.cos_cutoff) {
            spot = 0.0;
        } else if (light.exponent > 0.0) {
            spot = pow(c, light.exponent);
        }
    }
    vec3 ambient = m.ka * light.ambient * spot;
    float nl = dot(N, L);
    vec3 diffuse = m.kd * light.diffuse * max(nl, 0.0);
    vec3 specular = vec3(0.0);
    if (nl > 0.0) {
        vec3 R = reflect(L, N);
        specular = m.ks * light.specular * pow(max(dot(R, V), 0.0), m.shininess);
    }
    return ambient + att * spot * (diffuse + specular);
}
