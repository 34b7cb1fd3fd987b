#version 450
// D2 pass 1: casters' depth as seen from a light, for the shadow layer whose view is bound.
// The ash backend draws with the DRAW_BY_INSTANCE build: a vertex-only pass reads its
// caster's object by instance (scene.glsl), so a caster is one draw, nothing bound per draw.
// build variants: DRAW_BY_INSTANCE
#ifndef VERTEX_STAGE
#define VERTEX_STAGE 1
#endif
#include "scene.glsl"
#include "position.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

void main() {
    Object o = draw.object;
    write_draw_instance();
    gl_Position = scene_clip_position(o.model, a_position);
}
