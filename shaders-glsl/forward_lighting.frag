#version 450
// build variants: TRIANGLES PER_VERTEX
// Forward lighting (multisampled frames): the step's lights added onto the depth step,
// the scene drawn again with depth EQUAL so only the visible surface is lit.
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "kd_texture.glsl"
#include "shadow_map.glsl"
#include "vertex_terms.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
#ifdef PER_VERTEX
// Flat and Gouraud: the terms evaluated before the fragment stage (vertex_terms.glsl).
layout(location = 2) in vec3 terms_front[TERM_SLOTS];
layout(location = 2 + TERM_SLOTS) in vec3 terms_back[TERM_SLOTS];
#endif

#include "light_sum.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    // Where every lane of the pixel quad has the position (kd_texture.glsl says why).
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
    // Only shadowed lights look at the polygon's plane (the derivatives are taken in uniform
    // control flow: the condition is a specialisation constant).
    vec3 plane_normal = VARIANT_SHADOWS ? facing_plane_normal(v_world) : vec3(0.0);
    vec3 n_visibility = VARIANT_SHADOW_MAPS ? normalize(v_normal) * (gl_FrontFacing ? 1.0 : -1.0) : vec3(0.0);
#ifdef PER_VERTEX
    bool casts_shadows = draw.object.flags.y != 0u;
    vec3 total = per_vertex_light_sum(v_world, plane_normal, n_visibility, casts_shadows, gl_FrontFacing);
#else
    Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
    apply_kd_texture(s, draw.object, draw_primitive(), dpdx, dpdy);
    vec3 total = light_sum(s, plane_normal, n_visibility, pc.first_light, pc.light_count);
#endif
    // Last: a discarded lane's quad neighbours would take implicit derivatives (the shadow
    // atlas's lookups) from a lane that no longer runs.
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    out_color = vec4(total, 0.0);
}
