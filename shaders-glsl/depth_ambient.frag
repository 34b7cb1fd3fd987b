#version 450
// build variants: TRIANGLES
// The depth step of forward (multisampled) frames: depth, plus what every surface shows
// lit or shadowed (ambient.glsl) and the environment light (environment.glsl, where the
// frame has one: OUTPUT_ENVIRONMENT, with the draw group's variant).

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

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;

layout(location = 0) out vec4 out_color;

void main() {
    // Where every lane of the pixel quad has the position (kd_texture.glsl says why).
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
    vec3 total = ambient_term(draw.material, v_normal, gl_FrontFacing);
    if (OUTPUT_ENVIRONMENT) {
        Surface s = make_surface(draw.object, draw.material, draw_primitive(), v_world, v_normal, gl_FrontFacing);
        apply_kd_texture(s, draw.object, draw_primitive(), dpdx, dpdy);
        total += environment_light(s);
    }
    // Last: a discarded lane's quad neighbours would take implicit derivatives (the shadow
    // atlas's lookups) from a lane that no longer runs.
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    out_color = vec4(total, 1.0);
}
