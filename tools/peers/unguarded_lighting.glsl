// The exercise's formula with none of eggscene's guards, as the moderngl peer has it, written
// over eggscene's own uniforms: a replacement for the `lighting` chunk (point lights with
// attenuation, phong model, local viewer), so that `tools.bench --only guards` can draw it
// in eggscene's own renderer, alternating with the shipped program, and measure what the
// guards cost. GLSL's normalize, pow and an unordered sum: NaN where the shipped program
// documents a guard. Never shipped.

vec3 shade(vec3 p, vec3 n, Material m)
{
    vec3 color = m.ka * u_global_ambient;
    vec3 v = normalize(-p);
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        vec3 to_light = u_lights[i].position.xyz - p;
        float d = length(to_light);
        vec3 l = to_light / d;
        float att = 1.0 / (u_lights[i].constant + u_lights[i].linear * d
                           + u_lights[i].quadratic * d * d);
        color += m.ka * u_lights[i].ambient;
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            float s = max(dot(reflect(-l, n), v), 0.0);
            color += att * (m.kd * u_lights[i].diffuse * n_dot_l
                            + m.ks * u_lights[i].specular * pow(s, m.shininess));
        }
    }
    return color;
}
