// Linear intensity to the 8-bit code of the PNG, as src/lighting/encode.rs: tone map,
// clamp, then the IEC 61966-2-1 sRGB curve or no curve (linear).
// Which tone map and encoding: output.glsl.

vec3 tonemap(vec3 c, uint op) {
    if (op == TONEMAP_REINHARD) return c / (vec3(1.0) + c);
    if (op == TONEMAP_ACES) return (c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14);
    return c;
}

// The curve's power segment 1.055 c^(1/2.4) - 0.055 on [0.0031308, 1] as a degree-5
// minimax polynomial in t = c^(1/4) (two square roots): at most 0.0017 of a code from the
// exact curve, so the rounded code differs from the exactly rounded one only where the
// exact value lies that close to a half (0.1% of inputs, by one code), about as often as
// llvmpipe's own pow() does; a sixth of its cost per channel, which every pixel pays.
vec3 srgb_encode(vec3 v) {
    vec3 t = sqrt(sqrt(v));
    vec3 p = ((((SRGB_C5 * t + SRGB_C4) * t + SRGB_C3) * t + SRGB_C2) * t + SRGB_C1) * t + SRGB_C0;
    return mix(12.92 * v, p, greaterThan(v, vec3(0.0031308)));
}

// `[render] exposure` multiplies every linear value before the tone map (frame.ambient.w:
// 2^exposure, exactly 1 at 0 EV).
uvec4 encode_pixel(vec3 c) {
    c = clamp(tonemap(max(c * frame.ambient.w, vec3(0.0)), OUTPUT_TONEMAP), 0.0, 1.0);
    if (OUTPUT_ENCODING == ENCODING_SRGB) c = srgb_encode(c);
    return uvec4(uvec3(round(255.0 * c)), 255u);
}
