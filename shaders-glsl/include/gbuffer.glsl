// The G-buffer the depth step writes (gbuffer.frag) and deferred lighting steps read, one
// texel per pixel: everything make_surface and light_sum need, at full f32, so a deferred
// light computes the numbers a forward one would.
//   position: world xyz, plane normal x      normal: interpolated normal xyz, plane normal y
//   ids: object, gl_PrimitiveID, plane normal z (bits), 1 when front facing

layout(set = 2, binding = 1) uniform texture2D gbuffer_position;
layout(set = 2, binding = 2) uniform texture2D gbuffer_normal;
layout(set = 2, binding = 3) uniform utexture2D gbuffer_ids;

struct GSample {
    vec3 world;
    vec3 normal;
    vec3 plane_normal;
    uint object;
    uint primitive;
    bool front;
};

GSample read_gbuffer(ivec2 pixel) {
    vec4 p = texelFetch(gbuffer_position, pixel, 0);
    vec4 n = texelFetch(gbuffer_normal, pixel, 0);
    uvec4 ids = texelFetch(gbuffer_ids, pixel, 0);
    return GSample(p.xyz, n.xyz, vec3(p.w, n.w, uintBitsToFloat(ids.z)), ids.x, ids.y, ids.w != 0u);
}

// Lights [first, first + count) at the surface the G-buffer holds for `pixel`.
vec3 deferred_light_sum(ivec2 pixel, uint first, uint count) {
    GSample g = read_gbuffer(pixel);
    Object o = objects[g.object];
    Surface s = make_surface(o, materials[o.info.x], g.primitive, g.world, g.normal, g.front);
    vec3 n_visibility = normalize(g.normal) * (g.front ? 1.0 : -1.0);
    return light_sum(s, g.plane_normal, n_visibility, first, count);
}
