#version 450
// D2 pass 1: casters' depth as seen from a light, for the shadow layer whose view is bound.
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

void main() {
    Object o = draw.object;
    write_draw_instance();
    gl_Position = scene_clip_position(o.model, a_position);
}
