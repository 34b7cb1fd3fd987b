#version 450
// D1: a caster flattened onto a receiver's plane, seen by the camera. The bound view is the
// receiver's planar-shadow view (src/plan/planar.rs): view_proj = camera * M with
// M = shadow_matrix(plane, light), clip_plane the receiver's plane oriented toward the
// light (s(x) >= 0: nothing below the plane projects onto it) and clip_plane_2 its mirror
// at the light's height (s(x) <= h: nothing beyond a point light projects through it; a
// directional light keeps (0, 0, 0, 1)). The clip distances are taken on the caster's own
// world point, before M: M is linear, so clipping there clips the flattened triangle at
// the same points.
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec3 a_position;

// The caster's own world point, for a masked caster's cut-off (alpha_mask.frag): clip space
// is linear in it, so the perspective-correct interpolation gives the caster's point of
// every flattened pixel.
layout(location = 0) out vec3 v_world;

out float gl_ClipDistance[2];

void main() {
    write_draw_instance();
    vec4 world = object_to_world(draw.object.model, a_position);
    v_world = world.xyz;
    gl_Position = world_to_clip(world);
    gl_ClipDistance[0] = dot(view.clip_plane, world);
    gl_ClipDistance[1] = dot(view.clip_plane_2, world);
}
