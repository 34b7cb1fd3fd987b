#version 450
#extension GL_EXT_samplerless_texture_functions : require
// Resolve (nothing to average at 1 sample), tone map, encode.
#include "scene.glsl"
#include "output.glsl"
#include "encode.glsl"

layout(set = 2, binding = 0) uniform texture2D hdr;
layout(location = 0) out uvec4 out_code;

void main() {
    out_code = encode_pixel(texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb);
}
