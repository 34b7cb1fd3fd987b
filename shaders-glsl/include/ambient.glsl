// What every surface shows lit or shadowed: emissive + I_a k_a (L3); under the normals
// debug view its normal as a colour, under the shadow-mask and environment views nothing
// (the lights add their visibility, the environment its term). Needs output.glsl.

vec3 ambient_term(Material m, vec3 normal, bool front) {
    if (OUTPUT_DEBUG == DEBUG_NORMALS) {
        vec3 n = normalize(normal) * (front ? 1.0 : -1.0);
        return n * 0.5 + 0.5;
    }
    if (OUTPUT_DEBUG == DEBUG_SHADOW_MASK || OUTPUT_DEBUG == DEBUG_CASCADES
        || OUTPUT_DEBUG == DEBUG_ENVIRONMENT) return vec3(0.0);
    return m.emissive_ior.xyz + frame.ambient.xyz * m.ka.xyz;
}
