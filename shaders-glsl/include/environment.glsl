// The environment light on the GPU: the split sum of src/plan/environment.rs (its docs give
// the buffer's layout and why each part is what it is; docs/interface.md section 6,
// "Environment light"). Unshadowed; placed where the surface model places every light (flat
// at the polygon's centroid, Gouraud at the vertices, Phong per pixel), added once with the
// ambient term. Needs scene.glsl, variant.glsl, lighting.glsl and shading.glsl.

#include "environment_map.glsl"

// Specular level `entry` of the header (w x w/2 texels) toward r.
vec3 environment_level(uint entry, vec3 r) {
    uint w = environment_word(entry, 1u);
    return environment_map(environment_word(entry, 0u), w, w / 2u, r);
}

// The specular levels at roughness r (level i at i / (levels - 1), linear between).
vec3 environment_specular(vec3 r, float roughness) {
    uint levels = environment_word(0u, 3u);
    float t = roughness * float(levels - 1u);
    uint i = min(uint(t), levels - 2u);
    vec3 a = environment_level(ENVIRONMENT_LEVELS_AT + i, r);
    vec3 b = environment_level(ENVIRONMENT_LEVELS_AT + i + 1u, r);
    return mix(a, b, t - float(i));
}

// The environment's term at point p of normal n seen from unit v, for material m (its kd
// already textured) of index `material`: (k_d D(mu) + M(mu)) E(n)/pi + S(mu) L_r(R, r), plus
// the sun.
vec3 environment_at(Material m, uint material, vec3 n, vec3 v) {
    uint row = environment_word(0u, 0u) + material * (1u + 3u * uint(ENVIRONMENT_ROW));
    float mu = clamp(dot(n, v), 0.0, 1.0);
    float t = sqrt(mu) * float(ENVIRONMENT_ROW - 1);
    uint j = min(uint(t), uint(ENVIRONMENT_ROW - 2));
    float f = t - float(j);
    uint at = row + 1u + 3u * j;
    vec3 d = mix(environment_data[at].rgb, environment_data[at + 3u].rgb, f);
    vec3 s = mix(environment_data[at + 1u].rgb, environment_data[at + 4u].rgb, f);
    vec3 broad = mix(environment_data[at + 2u].rgb, environment_data[at + 5u].rgb, f);
    uint irradiance_width = environment_word(0u, 2u);
    vec3 irradiance = environment_map(environment_word(0u, 1u), irradiance_width, irradiance_width / 2u, n);
    vec3 total = (m.kd_shininess.rgb * d + broad) * irradiance;
    if (any(greaterThan(s, vec3(0.0)))) {
        total += s * environment_specular(reflect(-v, n), environment_data[row].x);
    }
    vec4 sun = environment_data[1];
    if (sun.w > 0.0) {
        // The disc as the directional light it equals, unshadowed.
        total += environment_data[2].rgb * reflectance_term(m, n, sun.xyz, v);
    }
    return total;
}

// The environment at surface s, where its shading model places lights (shading.glsl's shade).
vec3 environment_light(Surface s) {
    if (is_shading(SHADING_PHONG, s.shading)) {
        return environment_at(s.material, s.material_index, s.normal, toward_eye(s.position));
    }
    if (is_shading(SHADING_FLAT, s.shading)) {
        return environment_at(s.material, s.material_index, s.normal, toward_eye(s.flat_point));
    }
    vec3 sum = vec3(0.0);
    if (is_shading(SHADING_GOURAUD, s.shading)) {
        for (uint k = 0u; k < 3u; ++k) {
            Corner c = s.corners[k];
            sum += s.weights[k] * environment_at(s.material, s.material_index, c.normal, toward_eye(c.position));
        }
    }
    return sum;
}
