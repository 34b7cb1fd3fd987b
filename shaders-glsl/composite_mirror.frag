#version 450
#extension GL_EXT_samplerless_texture_functions : require
// build variants: MULTISAMPLE
// L1 (docs/interface.md, `mirror`): a mirror pixel shows its own lit value plus ks times
// the reflected image. The pipeline adds (Blend::Additive) onto the own value the camera's
// steps left; draw.material is the mirror's. Multisampled, each sample reads its own
// reflection sample (gl_SampleID runs the shader per sample, as the stencil decides).
#include "scene.glsl"

#ifdef MULTISAMPLE
layout(set = 2, binding = 3) uniform texture2DMS reflection;
#else
layout(set = 2, binding = 3) uniform texture2D reflection;
#endif
layout(location = 0) out vec4 out_color;

void main() {
#ifdef MULTISAMPLE
    vec3 reflected = texelFetch(reflection, ivec2(gl_FragCoord.xy), gl_SampleID).rgb;
#else
    vec3 reflected = texelFetch(reflection, ivec2(gl_FragCoord.xy), 0).rgb;
#endif
    out_color = vec4(draw.material.ks_roughness.rgb * reflected, 0.0);
}
