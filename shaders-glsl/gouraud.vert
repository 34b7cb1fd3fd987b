#version 450
// Gouraud shading (S2) in a forward step: scene.vert, plus the step's lights evaluated at
// each vertex with its normal (include/vertex_terms.glsl); the rasteriser interpolates the
// results with perspective-correct weights, as the lecture interpolates vertex intensities.
#include "scene.glsl"
#include "position.glsl"
#include "variant.glsl"
#include "lighting.glsl"
#include "vertex_terms.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec3 terms_front[TERM_SLOTS];
layout(location = 2 + TERM_SLOTS) out vec3 terms_back[TERM_SLOTS];

invariant gl_Position;
out float gl_ClipDistance[1];

void main() {
    Object o = draw.object;
    vec4 world = object_to_world(o.model, a_position);
    v_world = world.xyz;
    v_normal = normalize(mat3(o.normal_matrix) * a_normal);
    gl_Position = scene_clip_position(o.model, a_position);
    gl_ClipDistance[0] = dot(view.clip_plane, world);
    vertex_terms_both_sides(v_world, v_normal, terms_front, terms_back);
}
