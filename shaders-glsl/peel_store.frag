#version 450
#extension GL_EXT_samplerless_texture_functions : require
// T4 `exact`, step 2: the layer's depth becomes the scene's depth (depth ALWAYS), so step
// 3 shades exactly the layer's fragments (depth EQUAL) and the next layer peels only what
// lies nearer (LESS). Where the layer is empty the depth becomes 0: nothing nearer is left.
layout(set = 2, binding = 4) uniform texture2D peel_layer;

void main() {
    gl_FragDepth = texelFetch(peel_layer, ivec2(gl_FragCoord.xy), 0).r;
}
