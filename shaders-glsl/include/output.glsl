// Specialisation constants of what a frame outputs, set per pipeline with the frame's
// values (src/render/pipelines.rs): the debug view, the tone map and the encoding. A
// constant, not a frame uniform: llvmpipe runs every branch under a mask, so a curve or
// a debug view a frame does not use would cost each of its pixels.

layout(constant_id = 6) const uint OUTPUT_DEBUG = DEBUG_NONE;
layout(constant_id = 7) const uint OUTPUT_TONEMAP = TONEMAP_CLAMP;
layout(constant_id = 8) const uint OUTPUT_ENCODING = ENCODING_SRGB;
// The scene has an environment light (environment.glsl): the programs that add the ambient
// term add it too.
layout(constant_id = 15) const bool OUTPUT_ENVIRONMENT = false;
