#version 450
// build variants: CASTER
// glTF MASK for the programs that have no fragment stage of their own (src/plan/
// pipeline_key.rs `PipelineKey::masked`): a surface's depth or stencil where its coverage
// is at least its cut-off, nothing elsewhere. The camera's builds (the depth-stencil draws:
// receiver and mirror marks, the glass depth) take the level of detail from the pixel's
// derivatives as every pass drawing the surface does, so they keep exactly the depth step's
// fragments; CASTER (shadow maps, D1's flattened casters) samples level 0, as the
// reference's shadow rays do: a caster's holes do not depend on the map's resolution.
#define TRIANGLES 1
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "kd_texture.glsl"

// The surface's world point (scene.vert; planar.vert: the caster's, before it is flattened).
layout(location = 0) in vec3 v_world;

void main() {
#ifdef CASTER
    vec3 dpdx = vec3(0.0), dpdy = vec3(0.0);
#else
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
#endif
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
}
