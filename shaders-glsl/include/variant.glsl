// Specialisation constants of the lighting shader, set per pipeline (render/passes/lighting.rs)
// to the code its draws need: one BRDF, one shading model, the light kinds of its pass, and
// whether any of those lights attenuates, has shadow maps or shadows at all. ANY keeps the run-time
// switch. On lavapipe this matters more than anywhere: llvmpipe runs both sides of every
// branch under a mask, so each model left in the shader costs every pixel, taken or not.

layout(constant_id = 0) const uint VARIANT_BRDF = ANY;
layout(constant_id = 1) const uint VARIANT_SHADING = ANY;
layout(constant_id = 2) const uint VARIANT_LIGHT_KINDS = 7u; // bit (1 << LIGHT_*) per kind present
layout(constant_id = 3) const bool VARIANT_SHADOW_MAPS = true;
layout(constant_id = 4) const bool VARIANT_SHADOWS = true;
layout(constant_id = 5) const bool VARIANT_ATTENUATION = true; // some light attenuates (L6, L7)

bool variant_has_kind(uint kind) {
    return (VARIANT_LIGHT_KINDS & (1u << kind)) != 0u;
}
