#extension GL_EXT_control_flow_attributes : require
// The sum over a step's lights of visibility * f_att * spot * I_p * term at one surface
// point (docs/interface.md "Lighting, exactly"), shared by the forward and the deferred
// lighting steps. Under the shadow-mask debug view it sums visibility alone.
// Needs scene.glsl, variant.glsl, output.glsl, lighting.glsl, shading.glsl and shadow_map.glsl.

bool faces_light(Light light, vec3 p, vec3 n) {
    vec3 l = light.info.x == LIGHT_DIRECTIONAL ? -light.direction_cos_cutoff.xyz : light.position_range.xyz - p;
    return dot(n, l) > 0.0;
}

// The plane of the polygon a fragment lies on, facing the eye: from the derivatives of its
// world position, so call it before any branch.
vec3 facing_plane_normal(vec3 world) {
    vec3 n = normalize(cross(dFdx(world), dFdy(world)));
    return dot(n, view.eye.xyz - world) < 0.0 ? -n : n;
}

// Light `light`'s visibility at `position` (D2, D3): 0 or 1, or between for PCF and PCSS.
// `plane_normal` is the polygon's plane facing the eye, `n_visibility` the normal the
// shadow-map lookup offsets along, `casts_shadows` the surface's object's flag.
float light_visibility(Light light, vec3 position, vec3 plane_normal, vec3 n_visibility, bool casts_shadows) {
    uint technique = light.info.y;
    // D1 shadows receivers alone, through the stencil: a planar light leaves every other
    // surface unshadowed, its polygons facing away included, as the reference does.
    if (VARIANT_SHADOWS && technique != SHADOW_NONE && technique != SHADOW_PLANAR && casts_shadows
            && !faces_light(light, position, plane_normal)) {
        // A caster's polygon whose plane faces away from the light lies in its own shadow,
        // as a shadow ray from it would find; the stencil alone cannot say so here: this
        // point sits exactly on its own near cap, where the depth-fail count depends on the
        // view (the terminator band of smooth normals on a tessellated mesh). An object that
        // casts no shadow blocks no light, its own polygons included.
        return 0.0;
    }
    if (VARIANT_SHADOW_MAPS && (technique == SHADOW_MAP || technique == SHADOW_PCF || technique == SHADOW_PCSS)) {
        return shadow_map_visibility(light, position, n_visibility);
    }
#ifdef TRANSPARENT_SURFACE
    // Shadows on glass: the light's stencil count taken against this transparent surface
    // (its layer's depth, or its object's nearest surface), kept in the glass-lit mask.
    if (technique == SHADOW_VOLUME) return glass_lit(light);
    if (technique == SHADOW_PLANAR) {
        float lit = glass_lit(light);
        if (!planar_darkens()) return lit;
        // D1 darken: the light lights it anyway, and its shadow darkens the whole lit
        // value (transparent.frag), here where the light's index is a constant.
        if (lit == 0.0) glass_darkening *= uintBitsToFloat(frame.info.y);
        return 1.0;
    }
#endif
    return 1.0; // volume and planar lights are masked by the stencil
}

// Whether `light`'s visibility must be looked up where its term is `term`: a shadow map's
// lookup (a filter costs far more than a term) only where the light adds something, since
// where the term is 0 (the surface faces away, outside a spot's cone, past a range)
// visibility times it is 0. The stencil's lights always: D1 darken on glass darkens the
// whole value whatever this light adds (light_visibility).
bool needs_visibility(Light light, vec3 term) {
    uint t = light.info.y;
    bool mapped = t == SHADOW_MAP || t == SHADOW_PCF || t == SHADOW_PCSS;
    return !mapped || any(notEqual(term, vec3(0.0)));
}

// One light at surface s, added into `total`. light_visibility is called at one place: the
// driver inlines each call of it (the filters are most of the shader) before the output's
// constants drop the branches they leave unused, so two calls cost twice the pipeline
// build (measured: 0.73 s against 0.46 s for glass.toml's pipelines on lavapipe).
void add_light(inout vec3 total, Surface s, vec3 plane_normal, vec3 n_visibility, vec3 v, uint i) {
    Light light = lights[i];
    if (OUTPUT_DEBUG == DEBUG_CASCADES) {
        total += cascade_colour(light, s.position);
        return;
    }
    bool mask = OUTPUT_DEBUG == DEBUG_SHADOW_MASK;
    vec3 term = mask ? vec3(1.0) : shade(s, light, v);
    if (needs_visibility(light, term)) {
        float visibility = light_visibility(light, s.position, plane_normal, n_visibility, s.casts_shadows);
        if (mask) {
            total += vec3(visibility);
        } else if (visibility > 0.0) {
            total += visibility * term;
        }
    }
}

// Lights [first, first + count) at surface s; `plane_normal` is the polygon's plane facing
// the eye, `n_visibility` the normal the shadow-map lookup offsets along.
// llvmpipe loads a light once for all lanes only when its address is a constant plus push
// constants; a loop variable makes every lane gather it (about 2x the cost of a light). So
// a pipeline whose step has at most MAX_UNROLLED_LIGHTS (config.rs) lights is specialised
// to that count, and [[unroll]] makes the driver write the loop out once the count is known
// (Mesa unrolls a loop so marked whatever its size). Unrolled in the source instead, the
// SPIR-V held 32 inlined copies of add_light and a pipeline took 2 s to build, not 60 ms.
// Larger steps loop at run time: the same loop, whose count the driver cannot know, so it
// stays a loop. One loop for both keeps one copy of add_light in the SPIR-V, which the
// driver translates and optimises whole before it drops what the constants leave unused
// (two copies, a loop for each case: 120-190 ms per pipeline on lavapipe).
vec3 light_sum(Surface s, vec3 plane_normal, vec3 n_visibility, uint first, uint count) {
    vec3 v = toward_eye(s.position);
    vec3 total = vec3(0.0);
    uint n = VARIANT_LIGHT_COUNT == 0u ? count : VARIANT_LIGHT_COUNT;
    [[unroll]] for (uint k = 0u; k < n; ++k) {
        add_light(total, s, plane_normal, n_visibility, v, first + k);
    }
    return total;
}

#ifdef PER_VERTEX
// light_sum for a flat or Gouraud forward step whose terms came from the vertex or geometry
// stage (include/vertex_terms.glsl, the fragment's interpolated `terms_front` and
// `terms_back`): what is left per pixel is each shadowed light's visibility.
vec3 per_vertex_light_sum(vec3 world, vec3 plane_normal, vec3 n_visibility, bool casts_shadows, bool front) {
    front = front || !VARIANT_TWO_SIDED; // one-sided: the back is culled
    vec3 total = front ? terms_front[0] : terms_back[0];
    if (VARIANT_SHADOWS) {
        [[unroll]] for (uint k = 0u; k < VARIANT_LIGHT_COUNT; ++k) {
            uint slot = min(1u + k, uint(TERM_SLOTS - 1));
            vec3 term = front ? terms_front[slot] : terms_back[slot];
            Light light = lights[pc.first_light + k];
            if (needs_visibility(light, term)) {
                total += light_visibility(light, world, plane_normal, n_visibility, casts_shadows) * term;
            }
        }
    }
    return total;
}
#endif
