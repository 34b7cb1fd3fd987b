#version 450
// Scene geometry seen from the bound view: every step that draws the scene's surfaces.
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;

invariant gl_Position;
out float gl_ClipDistance[1];

void main() {
    Object o = draw.object;
    write_draw_instance(); // the fragment stage's draw record in DRAW_BY_INSTANCE builds (scene.glsl)
    vec4 world = object_to_world(o.model, a_position);
    v_world = world.xyz;
    // S2/S3: normalised per vertex (as the reference does) before it is interpolated; Phong
    // shading renormalises per pixel, so under a non-uniform scale both see the same normal.
    v_normal = normalize(mat3(o.normal_matrix) * a_normal);
    gl_Position = scene_clip_position(o.model, a_position);
    gl_ClipDistance[0] = dot(view.clip_plane, world);
}
