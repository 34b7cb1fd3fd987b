#version 450
// D3: shadow-volume vertices. w = 1 vertices lie on the caster and go through the scene's
// own position function (so caps tie exactly with the surfaces they start on) and are then
// biased away from the camera so that tie counts as depth fail. w = 0 vertices are the same
// points extruded to infinity: the homogeneous direction away from the light.
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec4 a_position;

invariant gl_Position;

void main() {
    Object o = draw.object;
    Light light = lights[pc.first_light];
    vec4 world = object_to_world(o.model, a_position.xyz);
    if (a_position.w == 0.0) {
        vec3 away = light.info.x == LIGHT_DIRECTIONAL ? light.direction_cos_cutoff.xyz : world.xyz - light.position_range.xyz;
        gl_Position = world_to_clip(vec4(away, 0.0));
    } else {
        gl_Position = world_to_clip(world);
        gl_Position.z += VOLUME_CAP_DEPTH_BIAS * gl_Position.w;
    }
}
