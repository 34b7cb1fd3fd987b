#version 450
#extension GL_EXT_samplerless_texture_functions : require
// Deferred lighting: the step's lights at the surface the G-buffer holds for this pixel,
// added into the HDR target; drawn as one full-screen triangle that the depth test keeps
// to covered pixels (and the stencil, for a volume light, to lit ones).
#include "scene.glsl"
#include "output.glsl"
#include "variant.glsl"
#include "position.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "shadow_map.glsl"
#include "light_sum.glsl"
#include "octahedral.glsl"
#include "gbuffer.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(deferred_light_sum(ivec2(gl_FragCoord.xy), pc.first_light, pc.light_count), 0.0);
}
