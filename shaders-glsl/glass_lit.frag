#version 450
// Shadows on glass: drawn over a full-screen triangle where one stencilled light's count
// bits are 0 (Preset::GlassLit), into that light's layer of the glass-lit mask, which was
// cleared to 0: 1 where the light reaches the transparent surface the counts were taken
// against, which transparent.frag then reads (light_sum.glsl, TRANSPARENT_SURFACE).
layout(location = 0) out float out_lit;

void main() {
    out_lit = 1.0;
}
