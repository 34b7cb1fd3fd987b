// Specialisation constants of the shaders that evaluate lights, set per pipeline
// (src/render/pipelines.rs `Variant`): the BRDFs and shading models its surfaces use, the light kinds
// of its lights, and whether any of them attenuates, has a range, shadow maps or shadows.
// The defaults keep every run-time switch. On lavapipe this matters more than anywhere:
// llvmpipe runs both sides of every branch under a mask, so each model left in the shader
// costs every pixel, taken or not.

// The wgpu backend sets them in the SPIR-V itself before naga reads it
// (src/wgpu_backend/specialize.rs), with the values the ash backend passes.
layout(constant_id = 0) const uint VARIANT_BRDFS = BRDF_ALL_BITS;       // bit (1 << BRDF_*)
layout(constant_id = 1) const uint VARIANT_SHADINGS = SHADING_ALL_BITS; // bit (1 << SHADING_*)
layout(constant_id = 2) const uint VARIANT_LIGHT_KINDS = LIGHT_ALL_BITS; // bit (1 << LIGHT_*)
layout(constant_id = 3) const bool VARIANT_SHADOW_MAPS = true;
layout(constant_id = 4) const bool VARIANT_SHADOWS = true;
layout(constant_id = 5) const bool VARIANT_ATTENUATION = true; // some light attenuates (L6, L7)
// (ids 6-8: output.glsl)
layout(constant_id = 9) const bool VARIANT_RANGE = true; // some light has a range
layout(constant_id = 10) const uint VARIANT_LIGHT_COUNT = 0u; // lights per step; 0: pc.light_count
layout(constant_id = 11) const bool VARIANT_TWO_SIDED = true; // some surface is two-sided
// The costly parts of the shadow-map lookup some light uses (bits MAP_*, src/config.rs).
layout(constant_id = 12) const uint VARIANT_MAP_FEATURES = MAP_PCSS | MAP_CASCADES | MAP_CUBE_SEAMS;
// Which surfaces have a kd texture: TEXTURES_NONE, _ALL or _SOME (src/config.rs says why).
layout(constant_id = 13) const uint VARIANT_TEXTURES = TEXTURES_SOME;
layout(constant_id = 14) const bool VARIANT_ONE_SIDED = true; // some surface is one-sided

bool variant_map(uint feature) {
    return (VARIANT_MAP_FEATURES & feature) != 0u;
}

bool variant_has_kind(uint kind) {
    return (VARIANT_LIGHT_KINDS & (1u << kind)) != 0u;
}

// Whether a surface whose code is `actual` uses model `code`: decided when the pipeline is
// made where the variant has that model only, or not at all.
bool is_brdf(uint code, uint actual) {
    return VARIANT_BRDFS == (1u << code) || ((VARIANT_BRDFS & (1u << code)) != 0u && actual == code);
}

bool is_shading(uint code, uint actual) {
    return VARIANT_SHADINGS == (1u << code) || ((VARIANT_SHADINGS & (1u << code)) != 0u && actual == code);
}
