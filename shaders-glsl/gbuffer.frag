#version 450
// build variants: TRIANGLES
// The depth step of deferred frames: depth, the ambient term (and the environment light)
// into the HDR target, and the
// surface (include/gbuffer.glsl) that each later lighting step reads instead of drawing
// the scene again.
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "kd_texture.glsl"
#include "ambient.glsl"
#include "environment.glsl"
#include "octahedral.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uvec4 out_surface_a;
layout(location = 2) out uvec4 out_surface_b;

void main() {
    // The polygon's plane facing the eye (as light_sum.glsl's facing_plane_normal).
    vec3 plane = normalize(cross(dFdx(v_world), dFdy(v_world)));
    if (dot(plane, view.eye.xyz - v_world) < 0.0) plane = -plane;
    // Where every lane of the pixel quad has the position (kd_texture.glsl says why).
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
    vec3 total = ambient_term(draw.material, v_normal, gl_FrontFacing);
    if (OUTPUT_ENVIRONMENT) {
        // The environment light with the ambient term (environment.glsl).
        Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
        apply_kd_texture(s, draw.object, draw_primitive(), dpdx, dpdy);
        total += environment_light(s);
    }
    // Last: a discarded lane's quad neighbours would take implicit derivatives (the shadow
    // atlas's lookups) from a lane that no longer runs.
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    out_color = vec4(total, 1.0);
    // include/gbuffer.glsl has the layout.
    out_surface_a = uvec4(floatBitsToUint(v_world), draw.object.flags.z | (gl_FrontFacing ? 1u << 31 : 0u));
    out_surface_b = uvec4(floatBitsToUint(octahedral_encode(normalize(v_normal))),
                          packSnorm2x16(octahedral_encode(plane)), draw_primitive());
}
