#version 450
// The depth step of forward (multisampled) frames: depth, plus what every surface shows
// lit or shadowed (ambient.glsl).
#include "scene.glsl"
#include "output.glsl"
#include "ambient.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(ambient_term(draw.material, v_normal, gl_FrontFacing), 1.0);
}
