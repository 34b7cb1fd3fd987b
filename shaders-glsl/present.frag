#version 450
#extension GL_EXT_samplerless_texture_functions : require
// The encoded frame onto a swapchain image: each 8-bit code c as c / 255 into a UNORM
// target, which stores exactly c again (the window shows the bytes a PNG would hold).
layout(set = 2, binding = 6) uniform utexture2D encoded;
layout(location = 0) out vec4 out_color;

void main() {
    uvec4 code = texelFetch(encoded, ivec2(gl_FragCoord.xy), 0);
    out_color = vec4(vec3(code.rgb) / 255.0, 1.0);
}
