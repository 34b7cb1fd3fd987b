#version 450
// D1 `planar_style = "darken"` (docs/interface.md): the factor the HDR target is multiplied
// by where the stencil counted a planar light's shadow. The pipeline blends src * dst
// (Blend::Multiply), so this writes planar_darken times the pixel's whole lit value.
#include "scene.glsl"

layout(location = 0) out vec4 out_factor;

void main() {
    out_factor = vec4(vec3(uintBitsToFloat(frame.info.y)), 1.0);
}
