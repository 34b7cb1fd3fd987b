#version 450
#extension GL_EXT_samplerless_texture_functions : require
// msaa = 4: the samples' linear values averaged, then tone map and encode (docs/interface.md).
#include "scene.glsl"
#include "output.glsl"
#include "encode.glsl"

layout(set = 2, binding = 0) uniform texture2DMS hdr;
layout(location = 0) out uvec4 out_code;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 4; ++i) sum += texelFetch(hdr, p, i).rgb;
    out_code = encode_pixel(sum * 0.25);
}
