#version 450
// build variants: TRIANGLES PER_VERTEX
// One pass for a whole frame without stencilled lights (1 sample): depth test LESS, the
// ambient term plus the step's lights, tone-mapped and encoded into the 8-bit target.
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
#include "ambient.glsl"
#include "environment.glsl"
#include "encode.glsl"

layout(location = 0) out uvec4 out_code;

void main() {
    // Where every lane of the pixel quad has the position (kd_texture.glsl says why).
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
    // Only shadowed lights look at the polygon's plane (the derivatives are taken in uniform
    // control flow: the condition is a specialisation constant).
    vec3 plane_normal = VARIANT_SHADOWS ? facing_plane_normal(v_world) : vec3(0.0);
    vec3 total = ambient_term(draw.material, v_normal, gl_FrontFacing);
    // A step without lights has a variant without light kinds: the loop is compiled out.
    if (VARIANT_LIGHT_KINDS != 0u) {
        vec3 n_visibility = VARIANT_SHADOW_MAPS ? normalize(v_normal) * (gl_FrontFacing ? 1.0 : -1.0) : vec3(0.0);
#ifdef PER_VERTEX
        bool casts_shadows = draw.object.flags.y != 0u;
        total += per_vertex_light_sum(v_world, plane_normal, n_visibility, casts_shadows, gl_FrontFacing);
#else
        Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
        apply_kd_texture(s, draw.object, draw_primitive(), dpdx, dpdy);
        total += light_sum(s, plane_normal, n_visibility, pc.first_light, pc.light_count);
        if (OUTPUT_ENVIRONMENT) total += environment_light(s);
#endif
    } else if (OUTPUT_ENVIRONMENT) {
        // The environment light with the ambient term (environment.glsl).
        Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
        apply_kd_texture(s, draw.object, draw_primitive(), dpdx, dpdy);
        total += environment_light(s);
    }
    // Last: a discarded lane's quad neighbours would take implicit derivatives (the shadow
    // atlas's lookups) from a lane that no longer runs.
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    out_code = encode_pixel(total);
}
