#version 450
// T4 `exact`, one depth-peeling layer, step 1: every transparent fragment nearer than the
// scene's depth (the opaque surface, or the layer peeled before) writes its depth, and the
// pipeline's MAX blend keeps the farthest: this layer's depth per pixel (0 where none).
layout(location = 0) out float out_depth;

void main() {
    out_depth = gl_FragCoord.z;
}
