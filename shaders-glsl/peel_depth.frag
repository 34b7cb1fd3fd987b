#version 450
// build variants: MASKED
#ifdef MASKED
// glTF MASK on a transparent surface: the fragments its other passes keep (kd_texture.glsl).
#define TRIANGLES 1
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "kd_texture.glsl"
layout(location = 0) in vec3 v_world;
#endif
// T4 `exact`, one depth-peeling layer, step 1: every transparent fragment nearer than the
// scene's depth (the opaque surface, or the layer peeled before) writes its depth, and the
// pipeline's MAX blend keeps the farthest: this layer's depth per pixel (0 where none).
layout(location = 0) out float out_depth;

void main() {
#ifdef MASKED
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dFdx(v_world), dFdy(v_world));
#endif
    out_depth = gl_FragCoord.z;
}
