#extension GL_EXT_control_flow_attributes : require
// S1 and S2 where the lecture evaluates them: in a forward step, the unshadowed term
// f_att * spot * I_p * term of the step's lights once per vertex (Gouraud, in gouraud.vert)
// or once per triangle at its polygon's centre with the polygon's normal (flat, in
// flat.geom), handed to the fragment stage as varyings; the fragment stage only multiplies
// by per-pixel visibility. Slot 0 holds the sum of the lights when the step has no shadows;
// with shadows, slot 1 + k holds the step's light k alone (at most MAX_PER_VERTEX_LIGHTS,
// config.rs), because each is multiplied by its own visibility.
// Needs scene.glsl, variant.glsl and lighting.glsl.

#define TERM_SLOTS (1 + MAX_PER_VERTEX_LIGHTS)

// The step's terms at point p with unit normal n (already turned to the side being lit).
void vertex_terms(vec3 p, vec3 n, out vec3 slots[TERM_SLOTS]) {
    for (int k = 0; k < TERM_SLOTS; ++k) {
        slots[k] = vec3(0.0);
    }
    vec3 v = normalize(view.eye.xyz - p);
    if (VARIANT_LIGHT_COUNT == 0u) {
        for (uint i = pc.first_light; i < pc.first_light + pc.light_count; ++i) {
            slots[0] += unshadowed(lights[i], draw.material, p, n, v);
        }
        return;
    }
    [[unroll]] for (uint k = 0u; k < VARIANT_LIGHT_COUNT; ++k) {
        vec3 t = unshadowed(lights[pc.first_light + k], draw.material, p, n, v);
        if (VARIANT_SHADOWS) {
            slots[min(1u + k, uint(TERM_SLOTS - 1))] = t;
        } else {
            slots[0] += t;
        }
    }
}

// Both sides' terms: the back's only for two-sided materials (a one-sided surface seen from
// behind is culled), whose normals turn toward the viewer. The variant says whether any
// surface it draws is two-sided: llvmpipe would evaluate the back's terms for every vertex,
// branch or not; and whether every one is, so that a variant of one draw group reads no
// flag (lavapipe compiles a shader again per draw for a branch on a per-draw uniform:
// VARIANT_TEXTURES in src/config.rs).
void vertex_terms_both_sides(vec3 p, vec3 n, out vec3 front[TERM_SLOTS], out vec3 back[TERM_SLOTS]) {
    vertex_terms(p, n, front);
    if (VARIANT_TWO_SIDED && (!VARIANT_ONE_SIDED || (draw.material.info.y & 1u) != 0u)) {
        vertex_terms(p, -n, back);
    } else {
        back = front;
    }
}
