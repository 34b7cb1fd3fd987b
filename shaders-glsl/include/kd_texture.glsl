// A material's kd texture (map_Kd; src/scene/texture.rs), set 4: the texture and its sampler
// bound apart (naga's SPIR-V reader takes no combined image samplers). For fragment shaders
// only: the level of detail comes from the derivatives across the pixel quad.
layout(set = 4, binding = 0) uniform texture2D kd_map;
layout(set = 4, binding = 1) uniform sampler kd_sampler;

// Where the material has a texture (flag bit 2, read only where the variant's surfaces are
// TEXTURES_SOME: variant.glsl), kd times the texel's linear colour at the
// surface point, before any light is evaluated: every shading model then uses that kd,
// Gouraud and flat at their vertices or centroid too (the texel is the pixel's, docs/
// interface.md "Textures"). The point's texture coordinates are its triangle's corners'
// weighted by its perspective-correct barycentrics, as the reference interpolates them.
//
// The level of detail comes from explicit gradients: `dpdx`, `dpdy` are the world position's
// change to the next pixel right and down (dFdx, dFdy of the interpolated position, taken by
// the caller where every lane of the quad has it), carried through the triangle's
// barycentrics. Implicit derivatives of coordinates computed here would not do: llvmpipe
// leaves values assigned inside a branch or loop unset in the quad's helper lanes, and
// differences against those picked the smallest level everywhere.
void apply_kd_texture(inout Surface s, Object o, uint primitive, vec3 dpdx, vec3 dpdy) {
    bool textured = VARIANT_TEXTURES == TEXTURES_ALL
        || (VARIANT_TEXTURES == TEXTURES_SOME && (s.material.info.y & 4u) != 0u);
    if (!textured) {
        return;
    }
    Corner c[3];
    vec2 corner_uv[3];
    for (uint k = 0u; k < 3u; ++k) {
        c[k] = fetch_corner(o, primitive, k);
        uint v = index_data[o.info.z + 3u * primitive + k] + o.info.w;
        corner_uv[k] = vec2(uv_data[2u * v], uv_data[2u * v + 1u]);
    }
    vec3 w = barycentrics(s.position, c[0], c[1], c[2]);
    // Barycentrics are affine in the point: their change along dp is the linear part alone.
    vec3 wx = barycentrics(c[0].position + dpdx, c[0], c[1], c[2]) - vec3(1.0, 0.0, 0.0);
    vec3 wy = barycentrics(c[0].position + dpdy, c[0], c[1], c[2]) - vec3(1.0, 0.0, 0.0);
    mat3x2 uvs = mat3x2(corner_uv[0], corner_uv[1], corner_uv[2]);
    vec2 uv = uvs * w;
    // v runs up and the file's first row is v = 1; the upload's first row is t = 0.
    vec2 flip = vec2(1.0, -1.0);
    vec3 texel = textureGrad(sampler2D(kd_map, kd_sampler), vec2(uv.x, 1.0 - uv.y),
                             flip * (uvs * wx), flip * (uvs * wy)).rgb;
    s.material.kd_shininess.rgb *= texel;
}
