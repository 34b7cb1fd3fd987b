#version 450
// build variants: TRIANGLES PER_VERTEX
// T2/T3: a transparent surface's own lit intensity I' (ambient, emissive and every light),
// which the pipeline's blending composites over what lies behind it (Blend::Interpolated
// or Blend::Filtered with the material's blend constant, Blend::InterpolatedAlpha with the
// coverage this shader writes as alpha). Drawn far to near after the
// opaque scene is lit, depth-tested against it, writing no depth.
// Map and pcf lights shadow it as they shadow any surface; volume and planar lights through
// their stencil counts, taken against this surface before it is drawn (the glass steps of
// plan/steps.rs) and kept per light in the glass-lit mask (light_sum.glsl,
// TRANSPARENT_SURFACE).
#extension GL_EXT_samplerless_texture_functions : require
#define TRANSPARENT_SURFACE 1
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

// Shadows on glass: 1 where a stencilled light's count was 0 at this pixel's transparent
// surface (glass_lit.frag), one layer per stencilled light.
layout(set = 2, binding = 5) uniform texture2DArray glass_lit_mask;

float glass_lit(Light light) {
    return texelFetch(glass_lit_mask, ivec3(ivec2(gl_FragCoord.xy), int(light.shadow.x)), 0).r;
}

// D1 `darken` (frame.info.y is planar_darken, -1 when the frame does not darken).
bool planar_darkens() {
    return uintBitsToFloat(frame.info.y) >= 0.0;
}

// D1 `darken` on glass: planar_darken once per planar light whose count shadows this
// surface, over its whole lit value, as the darken step does the opaque scene's
// (light_visibility multiplies it in as it meets each such light).
float glass_darkening = 1.0;

#include "light_sum.glsl"
#include "ambient.glsl"
#include "environment.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    // Where every lane of the pixel quad has the position (kd_texture.glsl says why).
    vec3 dpdx = dFdx(v_world), dpdy = dFdy(v_world);
    vec3 plane_normal = VARIANT_SHADOWS ? facing_plane_normal(v_world) : vec3(0.0);
    vec3 total = ambient_term(draw.material, v_normal, gl_FrontFacing);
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
    // Blend::InterpolatedAlpha (glTF BLEND with a texture): the coverage is 1 - k_t, the
    // blend's source factor; every other blend keeps the target's alpha.
    float alpha = 0.0;
    if ((ALPHA_MODES & ALPHA_PER_PIXEL) != 0u) {
        alpha = coverage(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    }
    // Last: a discarded lane's quad neighbours would take implicit derivatives (the shadow
    // atlas's lookups) from a lane that no longer runs.
    alpha_cut(draw.object, draw.material, draw_primitive(), v_world, dpdx, dpdy);
    out_color = vec4(total * glass_darkening, alpha);
}
