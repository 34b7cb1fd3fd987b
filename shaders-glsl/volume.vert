#version 450
// D3: shadow-volume vertices. w = 1 vertices lie on the caster and go through the scene's
// own position function (so caps tie exactly with the surfaces they start on) and are then
// biased away from the camera so that tie counts as depth fail, by VOLUME_CAP_DEPTH_BIAS
// times the largest clip coordinate: clipping rounds a new corner's depth in proportion to
// the coordinates it comes from, and the bias interpolates the same way (config.rs). w = 0 vertices are the same
// points extruded away from the light: to the frame's far plane dot(n, x) = h where the
// light has one (src/geometry/volume/extrusion.rs: point x = L + t (p - L), t = (h - n.L) /
// n.(p - L); directional x = p + t d, t = (h - n.p) / n.d), else to infinity, the
// homogeneous direction away from the light.
#define VOLUME_PUSH
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec4 a_position;

invariant gl_Position;

void main() {
    Object o = draw.object;
    write_draw_instance();
    Light light = lights[pc.first_light];
    vec4 world = object_to_world(o.model, a_position.xyz);
    if (a_position.w == 0.0) {
        bool directional = light.info.x == LIGHT_DIRECTIONAL;
        vec3 away = directional ? light.direction_cos_cutoff.xyz : world.xyz - light.position_range.xyz;
        if (pc.volume_bounded != 0u) {
            vec3 from = directional ? world.xyz : light.position_range.xyz;
            vec3 n = pc.volume_far_plane.xyz;
            float t = (pc.volume_far_plane.w - dot(n, from)) / dot(n, away);
            gl_Position = world_to_clip(vec4(from + t * away, 1.0));
        } else {
            gl_Position = world_to_clip(vec4(away, 0.0));
        }
    } else {
        gl_Position = world_to_clip(world);
        vec4 m = abs(gl_Position);
        gl_Position.z += VOLUME_CAP_DEPTH_BIAS * max(max(m.x, m.y), max(m.z, m.w));
    }
}
