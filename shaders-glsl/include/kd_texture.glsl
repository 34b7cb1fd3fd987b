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
// The texture coordinates of world point `p` on the draw's triangle `primitive`, and their
// change one pixel right and down (flipped to the upload's rows: t = 1 - v).
struct TexelAt {
    vec2 st;
    vec2 dx;
    vec2 dy;
};

TexelAt texel_at(Object o, uint primitive, vec3 p, vec3 dpdx, vec3 dpdy) {
    Corner c[3];
    vec2 corner_uv[3];
    for (uint k = 0u; k < 3u; ++k) {
        c[k] = fetch_corner(o, primitive, k);
        uint v = index_data[o.info.z + 3u * primitive + k] + o.info.w;
        corner_uv[k] = vec2(uv_data[2u * v], uv_data[2u * v + 1u]);
    }
    vec3 w = barycentrics(p, c[0], c[1], c[2]);
    // Barycentrics are affine in the point: their change along dp is the linear part alone.
    vec3 wx = barycentrics(c[0].position + dpdx, c[0], c[1], c[2]) - vec3(1.0, 0.0, 0.0);
    vec3 wy = barycentrics(c[0].position + dpdy, c[0], c[1], c[2]) - vec3(1.0, 0.0, 0.0);
    mat3x2 uvs = mat3x2(corner_uv[0], corner_uv[1], corner_uv[2]);
    vec2 uv = uvs * w;
    // v runs up and the file's first row is v = 1; the upload's first row is t = 0.
    vec2 flip = vec2(1.0, -1.0);
    return TexelAt(vec2(uv.x, 1.0 - uv.y), flip * (uvs * wx), flip * (uvs * wy));
}

void apply_kd_texture(inout Surface s, Object o, uint primitive, vec3 dpdx, vec3 dpdy) {
    bool textured = VARIANT_TEXTURES == TEXTURES_ALL
        || (VARIANT_TEXTURES == TEXTURES_SOME && (s.material.info.y & 4u) != 0u);
    if (!textured) {
        return;
    }
    TexelAt t = texel_at(o, primitive, s.position, dpdx, dpdy);
    vec3 texel = textureGrad(sampler2D(kd_map, kd_sampler), t.st, t.dx, t.dy).rgb;
    s.material.kd_shininess.rgb *= texel;
}

// Alpha (docs/interface.md "glTF materials"), set per pipeline (src/plan/pipeline_key.rs
// `PipelineKey::constants`): bit 0 its surfaces have an alpha cut-off (glTF MASK), bit 1
// its blend takes k_t = 1 - coverage per pixel (glTF BLEND with a texture,
// Blend::InterpolatedAlpha). 0, the default, compiles all of it out: every other pipeline
// keeps its fast path (no discard, no texel fetched for alpha).
layout(constant_id = 16) const uint ALPHA_MODES = 0u;
const uint ALPHA_CUTOFF = 1u;
const uint ALPHA_PER_PIXEL = 2u;

// The coverage at world point `p`: the material's factor times the kd texture's alpha,
// filtered as the colour is (dpdx = dpdy = 0: level 0, as shadow rays take it).
float coverage(Object o, Material m, uint primitive, vec3 p, vec3 dpdx, vec3 dpdy) {
    float a = m.filter_color.w;
    if ((m.info.y & 4u) != 0u) {
        TexelAt t = texel_at(o, primitive, p, dpdx, dpdy);
        a *= textureGrad(sampler2D(kd_map, kd_sampler), t.st, t.dx, t.dy).a;
    }
    return a;
}

// glTF MASK: the fragment is not there where its coverage is below the cut-off, in every
// pass that draws the surface (each with the same derivatives, so equal-depth passes see
// the same fragments). Called at the end of main, after every derivative the shader takes,
// implicit ones (a texture lookup's level of detail) too: a lane that has stopped leaves its
// quad neighbours' derivatives undefined (llvmpipe: shadow-atlas lookups at a cut-off's
// edge read as shadowed).
void alpha_cut(Object o, Material m, uint primitive, vec3 p, vec3 dpdx, vec3 dpdy) {
    if ((ALPHA_MODES & ALPHA_CUTOFF) != 0u && (m.info.y & 8u) != 0u
        && coverage(o, m, primitive, p, dpdx, dpdy) < uintBitsToFloat(m.info.w)) {
        discard;
    }
}
