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
// T4 `exact`, before the first layer is peeled: every transparent fragment nearer than the
// opaque scene (the pipeline culls and tests depth as peel_depth.frag's does) adds one code
// to its pixel's 8-bit count (additive blending), so the count says how many fragments the
// peeling can find there: how many layers the view needs (src/plan/peel.rs).
layout(location = 0) out float out_count;

void main() {
#ifdef MASKED
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dFdx(v_world), dFdy(v_world));
#endif
    out_count = 1.0 / 255.0;
}
