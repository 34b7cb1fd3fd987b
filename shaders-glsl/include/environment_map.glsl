// The environment buffer's words and its equirectangular maps (src/plan/environment.rs
// gives the layout), read by the environment light (environment.glsl) and the background
// (background.frag). Needs scene.glsl and lighting.glsl (PI).

// The header's entries: the background's, then specular level 0's.
const uint ENVIRONMENT_BACKGROUND_AT = 3u;
const uint ENVIRONMENT_LEVELS_AT = 4u;

uint environment_word(uint i, uint k) {
    return floatBitsToUint(environment_data[i][k]);
}

// An equirectangular map of w x h texels from vec4 `at` toward unit d: bilinear between
// texel centres, wrapping in u, clamped in v, as EquirectMap::bilinear_uv, with
// u = 0.5 + atan(x, -z) / 2 pi and v = acos(y) / pi (environment/map.rs).
vec3 environment_map(uint at, uint w, uint h, vec3 d) {
    float u = 0.5 + atan(d.x, -d.z) / (2.0 * PI);
    float v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    vec2 p = vec2(u * float(w), v * float(h)) - 0.5;
    vec2 p0 = floor(p);
    vec2 f = p - p0;
    int x0 = int(p0.x), y0 = int(p0.y);
    int iw = int(w), ih = int(h);
    uint xa = uint(((x0 % iw) + iw) % iw), xb = uint((((x0 + 1) % iw) + iw) % iw);
    uint ya = uint(clamp(y0, 0, ih - 1)), yb = uint(clamp(y0 + 1, 0, ih - 1));
    vec3 top = mix(environment_data[at + ya * w + xa].rgb, environment_data[at + ya * w + xb].rgb, f.x);
    vec3 bottom = mix(environment_data[at + yb * w + xa].rgb, environment_data[at + yb * w + xb].rgb, f.x);
    return mix(top, bottom, f.y);
}
