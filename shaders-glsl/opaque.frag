#version 450
// Pass 1 of every technique: depth, plus the light every surface shows lit or shadowed:
// emissive + I_a k_a (L3).
#include "scene.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) flat in uint v_object;
layout(location = 0) out vec4 out_color;

void main() {
    Material m = materials[objects[v_object].info.x];
    uint debug_mode = frame.counts.y;
    if (debug_mode == DEBUG_NORMALS) {
        vec3 n = normalize(v_normal) * (gl_FrontFacing ? 1.0 : -1.0);
        out_color = vec4(n * 0.5 + 0.5, 1.0);
    } else if (debug_mode == DEBUG_SHADOW_MASK) {
        out_color = vec4(0.0, 0.0, 0.0, 1.0);
    } else {
        out_color = vec4(m.emissive_ior.xyz + frame.ambient.xyz * m.ka.xyz, 1.0);
    }
}
