#version 450
// build variants: TRIANGLES
// The depth step of deferred frames: depth, the ambient term into the HDR target, and the
// surface (include/gbuffer.glsl) that each later lighting step reads instead of drawing
// the scene again.
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "ambient.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 0) out vec4 out_color;
layout(location = 1) out vec4 out_position;
layout(location = 2) out vec4 out_normal;
layout(location = 3) out uvec4 out_ids;

void main() {
    // The polygon's plane facing the eye (as light_sum.glsl's facing_plane_normal).
    vec3 plane = normalize(cross(dFdx(v_world), dFdy(v_world)));
    if (dot(plane, view.eye.xyz - v_world) < 0.0) plane = -plane;
    out_color = vec4(ambient_term(draw.material, v_normal, gl_FrontFacing), 1.0);
    out_position = vec4(v_world, plane.x);
    out_normal = vec4(v_normal, plane.y);
    uint primitive = draw_primitive();
    out_ids = uvec4(draw.object.flags.z, primitive, floatBitsToUint(plane.z), gl_FrontFacing ? 1u : 0u);
}
