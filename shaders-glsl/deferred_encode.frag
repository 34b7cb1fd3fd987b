#version 450
#extension GL_EXT_samplerless_texture_functions : require
// The last step of a deferred frame: the step's lights (those that need no stencil) at the
// G-buffer's surface, added to what the HDR target holds, tone-mapped and encoded. The depth
// test keeps it to covered pixels; the encoded target was cleared to the background's code.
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
#include "encode.glsl"

layout(set = 2, binding = 0) uniform texture2D hdr;
layout(location = 0) out uvec4 out_code;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec3 total = texelFetch(hdr, pixel, 0).rgb;
    // Without lights (a variant without light kinds) the G-buffer is not even read.
    if (VARIANT_LIGHT_KINDS != 0u) total += deferred_light_sum(pixel, pc.first_light, pc.light_count);
    out_code = encode_pixel(total);
}
