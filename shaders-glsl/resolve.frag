#version 450
#extension GL_EXT_samplerless_texture_functions : require
// The linear image's readback at msaa = 4 (docs/interface.md section 1): the samples'
// linear values averaged, as encode_ms.frag averages them before its tone map, written as
// they are.
#include "scene.glsl"

layout(set = 2, binding = 0) uniform texture2DMS hdr;
layout(location = 0) out vec4 out_linear;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 4; ++i) sum += texelFetch(hdr, p, i).rgb;
    out_linear = vec4(sum * 0.25, 1.0);
}
