// The output encoding (output.encoding: srgb): IEC 61966-2-1's piecewise sRGB function, a
// line near black and a 2.4 power above it (not a plain power 2.2), of a clamped linear
// colour; its constants are `eggscene.scene.output`'s.

vec3 srgb_encode(vec3 c)  // c: linear, in [0, 1]
{
    vec3 line = SRGB_SLOPE * c;
    vec3 curve = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(curve, line, vec3(lessThanEqual(c, vec3(SRGB_LINEAR_LIMIT))));
}
