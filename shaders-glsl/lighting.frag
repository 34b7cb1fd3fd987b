#version 450
// Additive lighting: the lights [first_light, first_light + light_count) looped in one
// shader (all lights that need no stencil share one pass; a stencilled light gets a pass
// of its own after its stencil is written). Depth EQUAL: only the visible surface is lit.
#include "scene.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "shadow_map.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) flat in uint v_object;
layout(location = 0) out vec4 out_color;

bool faces_light(Light light, vec3 p, vec3 n) {
    vec3 l = light.info.x == LIGHT_DIRECTIONAL ? -light.direction_cos_cutoff.xyz : light.position_range.xyz - p;
    return dot(n, l) > 0.0;
}

// pc.mode: 0 lit colour; 1 the shadow-mask debug view (visibility as grey).
void main() {
    // The polygon's own plane, facing the viewer (derivatives: before any branch).
    vec3 plane_normal = normalize(cross(dFdx(v_world), dFdy(v_world)));
    if (dot(plane_normal, frame.camera_position.xyz - v_world) < 0.0) plane_normal = -plane_normal;
    Surface s = make_surface(v_object, uint(gl_PrimitiveID), v_world, v_normal, gl_FrontFacing);
    vec3 n_visibility = normalize(v_normal) * (gl_FrontFacing ? 1.0 : -1.0);
    vec3 v = toward_camera(v_world);
    vec3 total = vec3(0.0);
    for (uint i = pc.first_light; i < pc.first_light + pc.light_count; ++i) {
        Light light = lights[i];
        uint technique = light.info.y;
        float visibility = 1.0; // volume and planar lights are masked by the stencil
        if (VARIANT_SHADOWS && technique != SHADOW_NONE && !faces_light(light, v_world, plane_normal)) {
            // A polygon whose plane faces away from the light lies in its own shadow, as a
            // shadow ray from it would find; the stencil alone cannot say so here: this
            // point sits exactly on its own near cap, where the depth-fail count depends on
            // the view (the terminator band of smooth normals on a tessellated mesh).
            visibility = 0.0;
        } else if (VARIANT_SHADOW_MAPS && (technique == SHADOW_MAP || technique == SHADOW_PCF)) {
            visibility = shadow_map_visibility(light, v_world, n_visibility);
        }
        if (pc.mode == 1u) {
            total += vec3(visibility);
        } else if (visibility > 0.0) {
            total += visibility * shade(s, light, v);
        }
    }
    out_color = vec4(total, 0.0);
}
