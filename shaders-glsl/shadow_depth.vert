#version 450
// D2 pass 1: casters' depth as seen from a light, into shadow layer pc.shadow_layer.
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

void main() {
    Object o = objects[gl_InstanceIndex];
    gl_Position = shadow_layers[pc.shadow_layer].view_proj * object_to_world(o.model, a_position);
}
