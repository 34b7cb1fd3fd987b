#version 450
// `background = "environment"`: what the ray from the view's eye through this pixel sees
// of the environment when it leaves the scene, Environment::seen (docs/interface.md section
// 4.9): the sky's gradient with its sun disc, or the map bilinear, evaluated as the
// reference evaluates it from the background section of the environment buffer
// (src/plan/environment.rs). Unexposed and untone-mapped, as the cleared colour it replaces.
#include "scene.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "lighting.glsl"
#include "environment_map.glsl"

layout(location = 0) in vec4 v_near_point;
layout(location = 0) out vec4 out_color;

// A gradient (uniform, hemisphere, sky) at vec4 `at`: zenith, horizon, ground, up, sun.
vec3 gradient_seen(uint at, vec3 d) {
    float e = dot(d, environment_data[at + 3u].xyz);
    vec3 l = e >= 0.0
        ? environment_data[at + 1u].rgb + (environment_data[at].rgb - environment_data[at + 1u].rgb) * min(e, 1.0)
        : environment_data[at + 2u].rgb;
    vec4 sun = environment_data[at + 4u];
    if (environment_data[at + 5u].w > 0.0 && dot(d, sun.xyz) >= sun.w) {
        l += environment_data[at + 5u].rgb;
    }
    return l;
}

// A map at vec4 `at` (its turn and intensity, then w x h texels): MapLight::radiance.
vec3 map_seen(uint at, uint w, uint h, vec3 d) {
    vec4 turn = environment_data[at];
    float s = turn.x, c = turn.y;
    vec3 m = vec3(d.x * c + d.z * s, d.y, -d.x * s + d.z * c);
    return environment_map(at + 1u, w, h, m) * turn.z;
}

void main() {
    vec3 d = normalize(v_near_point.xyz / v_near_point.w - view.eye.xyz);
    uint kind = environment_word(ENVIRONMENT_BACKGROUND_AT, 0u);
    uint at = environment_word(ENVIRONMENT_BACKGROUND_AT, 1u);
    vec3 seen = kind == BACKDROP_MAP
        ? map_seen(at, environment_word(ENVIRONMENT_BACKGROUND_AT, 2u), environment_word(ENVIRONMENT_BACKGROUND_AT, 3u), d)
        : gradient_seen(at, d);
    out_color = vec4(seen, 1.0);
}
