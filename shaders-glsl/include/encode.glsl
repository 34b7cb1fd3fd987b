// Linear intensity to the 8-bit code of the PNG, as src/lighting/encode.rs: tone map,
// clamp, then the exact IEC 61966-2-1 sRGB curve or no curve (linear).
// Which tone map and encoding: output.glsl.

vec3 tonemap(vec3 c, uint op) {
    if (op == TONEMAP_REINHARD) return c / (vec3(1.0) + c);
    if (op == TONEMAP_ACES) return (c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14);
    return c;
}

float srgb_encode(float v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

uvec4 encode_pixel(vec3 c) {
    c = clamp(tonemap(max(c, vec3(0.0)), OUTPUT_TONEMAP), 0.0, 1.0);
    if (OUTPUT_ENCODING == ENCODING_SRGB) c = vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b));
    return uvec4(uvec3(round(255.0 * c)), 255u);
}
