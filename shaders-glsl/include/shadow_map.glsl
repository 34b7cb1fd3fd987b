// D2: shadow-map lookup. A point is lit when its depth in light space is not greater than
// the depth stored in the map (compare op LESS_OR_EQUAL). Layers: one per 2D map (spot,
// directional), six per cube map (point lights, wide spots) in the order of Vulkan's
// cube-map face table (+X, -X, +Y, -Y, +Z, -Z); each face's projection divides by the major
// axis, so the stored and compared depth is perspective depth along that axis.

layout(set = 1, binding = 4) uniform texture2DArray shadow_atlas;
layout(set = 1, binding = 5) uniform samplerShadow shadow_nearest; // one binary test
layout(set = 1, binding = 6) uniform samplerShadow shadow_linear;  // 2x2 bilinear of tests

// Vulkan's cube-map face for direction r: the major axis decides.
uint cube_face(vec3 r) {
    vec3 a = abs(r);
    if (a.x >= a.y && a.x >= a.z) return r.x >= 0.0 ? 0u : 1u;
    if (a.y >= a.z) return r.y >= 0.0 ? 2u : 3u;
    return r.z >= 0.0 ? 4u : 5u;
}

vec3 light_ndc(ShadowLayer s, vec3 p) {
    vec4 c = s.view_proj * vec4(p, 1.0);
    return c.xyz / c.w;
}

// Receiver-plane depth bias for PCF: a tap k texels from the lookup point must compare the
// depth of the receiver's own plane there, not the centre's depth, or a wide kernel on a
// slanted receiver shadows itself. Returns d(depth) / d(ndc.xy) along the plane with normal
// n through p, from two tangent steps of `step` world units projected into the map.
vec2 receiver_plane_gradient(ShadowLayer s, vec3 p, vec3 n, vec3 ndc, float step) {
    vec3 t1 = normalize(cross(n, abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
    vec3 t2 = cross(n, t1);
    vec3 a = light_ndc(s, p + t1 * step) - ndc;
    vec3 b = light_ndc(s, p + t2 * step) - ndc;
    float det = a.x * b.y - a.y * b.x;
    if (abs(det) < 1e-20) return vec2(0.0); // the receiver is edge-on to the light
    return vec2(a.z * b.y - b.z * a.y, b.z * a.x - a.z * b.x) / det;
}

// The point q of the plane through p with normal n that the layer's matrix `vp` projects to
// `ndc` (xy), in xyz; w 1, or 0 where the plane is edge-on to that ray. Two rows of the
// projection (ndc.x clip.w = clip.x, the same for y) and the plane are three linear
// equations in q, solved by Cramer's rule (no matrix inverse: wgpu's shaders have none).
vec4 on_receiver_plane(mat4 vp, vec2 ndc, vec3 n, vec3 p) {
    vec4 row0 = vec4(vp[0][0], vp[1][0], vp[2][0], vp[3][0]);
    vec4 row1 = vec4(vp[0][1], vp[1][1], vp[2][1], vp[3][1]);
    vec4 row3 = vec4(vp[0][3], vp[1][3], vp[2][3], vp[3][3]);
    vec4 a = row0 - ndc.x * row3;
    vec4 b = row1 - ndc.y * row3;
    vec4 c = vec4(n, -dot(n, p));
    vec3 bc = cross(b.xyz, c.xyz);
    float det = dot(a.xyz, bc);
    if (abs(det) < 1e-12) return vec4(0.0);
    vec3 q = -(a.w * bc + b.w * cross(c.xyz, a.xyz) + c.w * cross(a.xyz, b.xyz)) / det;
    return vec4(q, 1.0);
}

#include "pcss.glsl"

// Visibility in [0, 1] of `light` at world point p with (unit) surface normal n, in the map
// (or cube map) whose first layer is `first_layer`.
float layer_visibility(Light light, uint first_layer, vec3 p, vec3 n) {
    uint layer = first_layer;
    bool cube = light.shadow.y == 6u;
    // The world size of a texel at p: every cube face has the same projection, whose clip w
    // is the distance along the major axis.
    ShadowLayer s = shadow_layers[layer];
    vec3 r = p - light.position_range.xyz;
    float w = cube ? max(max(abs(r.x), abs(r.y)), abs(r.z)) : (s.view_proj * vec4(p, 1.0)).w;
    float texel = s.params.w > 0.5 ? s.params.z * w : s.params.z;

    // Normal offset: move the lookup off the surface by a few texels' world size, more at
    // grazing angles (sin of the angle between N and L), so surfaces do not shadow themselves.
    vec3 l = light.info.x == LIGHT_DIRECTIONAL ? -light.direction_cos_cutoff.xyz : normalize(-r);
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    // The light's own `normal_offset` (texels) adds to the built-in one.
    float offset_texels = SHADOW_MAP_NORMAL_OFFSET_TEXELS + uintBitsToFloat(light.info.w);
    p += n * (offset_texels * texel * sqrt(1.0 - n_dot_l * n_dot_l));
    // A cube map's face is chosen for the offset point, so the lookup never leaves its face.
    if (cube) {
        layer += cube_face(p - light.position_range.xyz);
        s = shadow_layers[layer];
    }
    vec4 clip = s.view_proj * vec4(p, 1.0);

    vec3 ndc = clip.xyz / clip.w;
    // The layer's matrix is in the backend's clip space, as it was rendered with: ndc xy
    // runs over the map as the rasterizer filled it (Vulkan: ndc y = -1 is the first row).
    vec2 uv = ndc.xy * 0.5 + 0.5;
    // Outside the light's frustum nothing was rendered: lit.
    if (clip.w <= 0.0 || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    // The light's own `shadow_bias` (map depth units) adds to the bias the map was drawn
    // with: the receiver compares as if that much nearer the light.
    float bias = uintBitsToFloat(light.shadow.w);
    float depth = max(ndc.z - bias, 0.0);
    if (variant_map(MAP_PCSS) && light.info.y == SHADOW_PCSS) return pcss_visibility(light, p, n, s, first_layer, texel, bias);
    float scale = s.params.x;
    float size = s.params.y;
    if (light.info.y == SHADOW_MAP) {
        return texture(sampler2DArrayShadow(shadow_atlas, shadow_nearest), vec4(uv * scale, float(layer), depth));
    }
    // PCF: the average of a kernel x kernel grid of bilinear compare taps one texel apart,
    // read as what they add up to: each texel of the (kernel + 1)^2 around the lookup point
    // with a separable weight (1, but 1 - f and f at the first and last column and row, f
    // the point's fraction of a texel), a 2 x 2 block of them per textureGather (four
    // comparisons a fetch), each block compared at the receiver plane's depth at its centre.
    // Blocks stay inside this light's part of the atlas (their centre clamped a texel from
    // its rim; a 2D map's edge texels repeat). A cube map's block beyond its face's rim is
    // the receiver-plane point under its centre, projected into the face it lies in, so the
    // kernel crosses seams (as pcss's taps do, pcss.glsl).
    int radius = int(light.shadow.z) / 2;
    vec2 gradient = receiver_plane_gradient(s, p, n, ndc, texel);
    vec2 at = uv * size - 0.5; // texel centres at whole numbers
    vec2 base = floor(at);
    vec2 f = at - base;
    float sum = 0.0;
    for (int by = 0; by <= radius; ++by) {
        for (int bx = 0; bx <= radius; ++bx) {
            // The block's texels: base + k and base + k + 1 in each direction.
            ivec2 k = ivec2(2 * bx - radius, 2 * by - radius);
            vec2 first = vec2(k.x == -radius ? 1.0 - f.x : 1.0, k.y == -radius ? 1.0 - f.y : 1.0);
            vec2 second = vec2(k.x + 1 == radius + 1 ? f.x : 1.0, k.y + 1 == radius + 1 ? f.y : 1.0);
            // The corner between the block's four texel centres, and its offset from the
            // lookup point in texels.
            vec2 corner = base + vec2(k) + 0.5;
            vec2 t = (corner + 0.5) / size;
            vec2 offset = corner - at;
            vec3 tap = vec3(clamp(t, vec2(1.0 / size), vec2(1.0 - 1.0 / size)) * scale, float(layer));
            float tap_depth = max(depth + dot(gradient, offset * (2.0 / size)), 0.0);
            if (variant_map(MAP_CUBE_SEAMS) && cube && (any(lessThan(t, vec2(0.0))) || any(greaterThan(t, vec2(1.0))))) {
                vec4 q = on_receiver_plane(s.view_proj, t * 2.0 - 1.0, n, p);
                if (q.w > 0.0) {
                    uint face = light.shadow.x + cube_face(q.xyz - light.position_range.xyz);
                    vec4 c = shadow_layers[face].view_proj * vec4(q.xyz, 1.0);
                    tap = vec3(clamp(c.xy / c.w * 0.5 + 0.5, vec2(1.0 / size), vec2(1.0 - 1.0 / size)) * scale, float(face));
                    tap_depth = max(c.z / c.w - bias, 0.0);
                }
            }
            // x: (u0, v1), y: (u1, v1), z: (u1, v0), w: (u0, v0).
            vec4 lit = textureGather(sampler2DArrayShadow(shadow_atlas, shadow_linear), tap, tap_depth);
            sum += dot(lit, vec4(first.x * second.y, second.x * second.y, second.x * first.y, first.x * first.y));
        }
    }
    float taps = float((2 * radius + 1) * (2 * radius + 1));
    return sum / taps;
}

// `--debug cascades`: the cascade `shadow_map_visibility` reads first at p (red, green, blue,
// yellow), black where none covers it; a light without cascades shows its one map's red.
vec3 cascade_colour(Light light, vec3 p) {
    const vec3 colours[4] = vec3[4](vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(0.0, 0.0, 1.0), vec3(1.0, 1.0, 0.0));
    bool cascaded = light.info.x == LIGHT_DIRECTIONAL;
    uint count = cascaded ? light.shadow.y : 1u;
    for (uint i = 0u; i < count; ++i) {
        vec3 ndc = light_ndc(shadow_layers[light.shadow.x + i], p);
        if (!cascaded || max(abs(ndc.x), abs(ndc.y)) < 1.0) return colours[i];
    }
    return vec3(0.0);
}

// Visibility in [0, 1] of `light` at world point p with (unit) surface normal n. A
// directional light with cascades (geometry/cascades.rs) has one map per slice of the view,
// nearest first: p takes the first whose map holds it, which is the finest one that covers
// it, whichever view (camera or mirror) it is seen from. Over the outer CASCADE_BLEND_BAND
// of that map's half-width, visibility blends into the next cascade's, so the step in
// resolution leaves no seam. Beyond the last cascade nothing was rendered: lit.
float shadow_map_visibility(Light light, vec3 p, vec3 n) {
    uint count = light.shadow.y;
    if (!variant_map(MAP_CASCADES) || light.info.x != LIGHT_DIRECTIONAL || count == 1u) {
        return layer_visibility(light, light.shadow.x, p, n);
    }
    for (uint i = 0u; i < count; ++i) {
        vec3 ndc = light_ndc(shadow_layers[light.shadow.x + i], p);
        // 1 at the map's centre, 0 at its rim.
        float inside = 1.0 - max(abs(ndc.x), abs(ndc.y));
        if (inside <= 0.0) continue;
        float v = layer_visibility(light, light.shadow.x + i, p, n);
        if (inside >= CASCADE_BLEND_BAND || i + 1u == count) return v;
        float next = layer_visibility(light, light.shadow.x + i + 1u, p, n);
        return mix(next, v, inside / CASCADE_BLEND_BAND);
    }
    return 1.0;
}
