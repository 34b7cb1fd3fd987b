// D2 with a light of size: percentage-closer soft shadows (Fernando 2005). A receiver at
// distance d_r from a disc light of radius R, behind blockers at d_b, sees the disc through
// the cone from itself to the disc; by similar triangles that cone's cross-section at the
// receiver's distance, as seen from the light, has radius
//     w = R (d_r - d_b) / d_b                      (point and spot: the penumbra's half-width)
//     w = tan(angular radius) (d_r - d_b)          (directional: the orthographic map's form)
// and visibility is the share of it the map does not shadow. So: (1) search the map over the
// cross-section for blockers no nearer the light than PCSS_SEARCH_NEAR_FRACTION of d_r and
// average their distance; (2) filter the depth test over the disc of radius w.
// Taps are world points on the receiver's plane, each projected into its own layer: a cube
// map's taps pick their face, so a kernel crosses seams. Needs shadow_map.glsl.

// The atlas read as depth values, for the blocker search: a binding never used with a
// comparison sampler (naga rejects one image sampled both ways).
layout(set = 1, binding = 8) uniform texture2DArray shadow_atlas_depth;
layout(set = 1, binding = 9) uniform sampler shadow_depth_nearest;

// Tap k of n of a Vogel disc (a golden-angle spiral) in the unit disc: radius
// sqrt((k + 0.5) / n) gives each tap an equal area, the golden angle between successive
// taps keeps every two apart; `rotation` turns the pattern per pixel, so that the banding
// of few taps becomes fine noise.
vec2 vogel_disc(int k, int n, float rotation) {
    float r = sqrt((float(k) + 0.5) / float(n));
    float a = float(k) * 2.39996323 + rotation;
    return r * vec2(cos(a), sin(a));
}

// Interleaved gradient noise (Jimenez 2014): a fixed angle per pixel.
float pcss_rotation(vec2 pixel) {
    return 6.28318531 * fract(52.9829189 * fract(dot(pixel, vec2(0.06711056, 0.00583715))));
}

// One tap: the receiver-plane point under `q` along the light's ray, its layer, its uv in
// the atlas (clamped half a texel inside the layer, the light's part of the atlas) and its
// depth there; `dist_scale` turns a depth's w into distance from the light (perspective).
struct PcssTap {
    vec3 atlas;  // uv * scale, layer
    float depth;
    float w;
    float dist_scale;
};

PcssTap pcss_tap(Light light, ShadowLayer s, mat4 faces[6], uint first_layer, bool cube,
                 bool directional, vec3 p, vec3 n, vec3 axis, vec3 q, float bias) {
    vec3 lp = light.position_range.xyz;
    // Onto the receiver's plane (through p, normal n) along the light's ray through q, so each
    // tap compares the plane's own depth there (receiver-plane depth); a grazing plane is
    // clamped to a factor of 2 either way.
    if (directional) {
        float along = dot(n, axis);
        float s = abs(along) > 1e-3 ? dot(n, p - q) / along : 0.0;
        float reach = 2.0 * length(q - p);
        q += axis * clamp(s, -reach, reach);
    } else {
        float along = dot(n, q - lp);
        float t = abs(along) > 1e-12 ? dot(n, p - lp) / along : 1.0;
        q = lp + (q - lp) * clamp(t, 0.5, 2.0);
    }
    // A 2D map's taps share the receiver's layer `s`; a cube map's pick their own face
    // among the six matrices read once per pixel (llvmpipe gathers a storage-buffer read
    // lane by lane, so not once per tap). The faces share size and scale.
    uint layer = first_layer;
    mat4 view_proj = s.view_proj;
    if (cube) {
        uint face = cube_face(q - lp);
        layer += face;
        view_proj = faces[0];
        for (uint f = 1u; f < 6u; ++f) {
            if (face == f) view_proj = faces[f];
        }
    }
    vec4 clip = view_proj * vec4(q, 1.0);
    float size = s.params.y;
    // A texel from the rim: the 2x2 block a gather reads stays in the light's part.
    vec2 uv = clamp(clip.xy / clip.w * 0.5 + 0.5, vec2(1.0 / size), vec2(1.0 - 1.0 / size));
    PcssTap tap;
    tap.atlas = vec3(uv * s.params.x, float(layer));
    tap.depth = max(clip.z / clip.w - bias, 0.0);
    tap.w = clip.w;
    tap.dist_scale = directional ? 1.0 : length(q - lp) / clip.w;
    return tap;
}

// Visibility in [0, 1] of a pcss light of size (light.attenuation.w: the disc's radius, or
// tan of a directional light's angular radius) at p, already moved by the normal offset;
// `s` is the layer p falls in and `map` that of its map (a cascade's; a cube map's first
// face), `texel` a texel's world size at p, `bias` the light's shadow_bias.
float pcss_visibility(Light light, vec3 p, vec3 n, ShadowLayer s, uint map, float texel, float bias) {
    bool directional = light.info.x == LIGHT_DIRECTIONAL;
    bool cube = light.shadow.y == 6u;
    uint first_layer = map;
    vec3 lp = light.position_range.xyz;
    float light_size = light.attenuation.w;
    vec3 axis = directional ? normalize(light.direction_cos_cutoff.xyz) : normalize(p - lp);
    vec3 t1 = normalize(cross(axis, abs(axis.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
    vec3 t2 = cross(axis, t1);
    float rotation = pcss_rotation(gl_FragCoord.xy);
    mat4 faces[6];
    if (cube) {
        for (uint f = 0u; f < 6u; ++f) faces[f] = shadow_layers[first_layer + f].view_proj;
    }

    vec4 clip = s.view_proj * vec4(p, 1.0);
    float receiver_depth = clip.z / clip.w - bias;
    float receiver_dist = length(p - lp);
    // Perspective: clip.z = alpha clip.w + beta for every point (the projection's depth row;
    // at the light, w = 0 and clip.z = beta), so a stored depth z lies at w = beta / (z - alpha).
    float beta = (s.view_proj * vec4(lp, 1.0)).z;
    float alpha = (clip.z - beta) / clip.w;
    // Orthographic: depth grows linearly along the light's direction, this much per world unit.
    vec3 depth_row = vec3(s.view_proj[0][2], s.view_proj[1][2], s.view_proj[2][2]);
    float depth_per_unit = max(abs(dot(depth_row, axis)), 1e-12);
    float max_radius = PCSS_MAX_RADIUS_TEXELS * texel;

    // (1) Blocker search over the cone's cross-section at the search's near plane.
    float search = directional
        ? light_size * receiver_depth / depth_per_unit
        : light_size * (1.0 / PCSS_SEARCH_NEAR_FRACTION - 1.0);
    search = min(search, max_radius);
    float blockers = 0.0;
    float blocker_sum = 0.0; // distance from the light, or the depth gap (orthographic)
    // Each tap gathers the 2x2 depths around its point: four samples a fetch.
    for (int k = 0; k < PCSS_BLOCKER_TAPS; ++k) {
        vec2 d = vogel_disc(k, PCSS_BLOCKER_TAPS, rotation) * search;
        PcssTap tap = pcss_tap(light, s, faces, first_layer, cube, directional, p, n, axis, p + t1 * d.x + t2 * d.y, bias);
        vec4 stored4 = textureGather(sampler2DArray(shadow_atlas_depth, shadow_depth_nearest), tap.atlas, 0);
        for (int c = 0; c < 4; ++c) {
            float stored = stored4[c];
            if (stored < tap.depth) {
                blockers += 1.0;
                blocker_sum += directional
                    ? (tap.depth - stored) / depth_per_unit
                    : beta / (stored - alpha) * tap.dist_scale;
            }
        }
    }
    if (blockers == 0.0) return 1.0;
    float mean = blocker_sum / blockers;
    // (2) The penumbra's half-width by similar triangles, then the filter over it.
    float width = directional
        ? light_size * mean
        : light_size * max(receiver_dist - mean, 0.0) / max(mean, 1e-6);
    width = min(width, max_radius);
    // Each tap gathers the four depth tests of the 2x2 texels around its point, weighted
    // alike: four samples of the disc a fetch.
    float sum = 0.0;
    for (int k = 0; k < PCSS_FILTER_TAPS; ++k) {
        vec2 d = vogel_disc(k, PCSS_FILTER_TAPS, rotation) * width;
        PcssTap tap = pcss_tap(light, s, faces, first_layer, cube, directional, p, n, axis, p + t1 * d.x + t2 * d.y, bias);
        vec4 lit = textureGather(sampler2DArrayShadow(shadow_atlas, shadow_linear), tap.atlas, tap.depth);
        sum += lit.x + lit.y + lit.z + lit.w;
    }
    return sum / float(4 * PCSS_FILTER_TAPS);
}
