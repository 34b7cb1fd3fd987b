#version 450
// build variants: TRIANGLES
// Forward lighting (multisampled frames): the step's lights added onto the depth step,
// the scene drawn again with depth EQUAL so only the visible surface is lit.
#include "scene.glsl"
#include "primitive.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "shadow_map.glsl"
#include "light_sum.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 0) out vec4 out_color;

void main() {
    // Only shadowed lights look at the polygon's plane (the derivatives are taken in uniform
    // control flow: the condition is a specialisation constant).
    vec3 plane_normal = VARIANT_SHADOWS ? facing_plane_normal(v_world) : vec3(0.0);
    Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
    vec3 n_visibility = VARIANT_SHADOW_MAPS ? normalize(v_normal) * (gl_FrontFacing ? 1.0 : -1.0) : vec3(0.0);
    out_color = vec4(light_sum(s, plane_normal, n_visibility, pc.first_light, pc.light_count), 0.0);
}
