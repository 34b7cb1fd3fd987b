// The G-buffer the depth step writes (gbuffer.frag) and deferred lighting steps read, one
// texel per pixel in two RGBA32UI targets: everything make_surface and light_sum need, the
// position and the normal at full f32, so a deferred light computes the numbers a forward
// one would (32 bytes a pixel: llvmpipe pays for every target byte the depth step writes).
//   a: world x, y, z (f32 bits), object | 1 << 31 when front facing
//   b: unit normal, octahedral (two f32 bits); the polygon's plane facing the eye,
//      octahedral in two snorm16; gl_PrimitiveID (flat and Gouraud shading)

layout(set = 2, binding = 1) uniform utexture2D gbuffer_a;
layout(set = 2, binding = 2) uniform utexture2D gbuffer_b;

struct GSample {
    vec3 world;
    vec3 normal;
    vec3 plane_normal;
    uint object;
    uint primitive;
    bool front;
};

GSample read_gbuffer(ivec2 pixel) {
    uvec4 a = texelFetch(gbuffer_a, pixel, 0);
    uvec4 b = texelFetch(gbuffer_b, pixel, 0);
    return GSample(uintBitsToFloat(a.xyz), octahedral_decode(uintBitsToFloat(b.xy)),
                   octahedral_decode(unpackSnorm2x16(b.z)), a.w & 0x7fffffffu, b.w, (a.w >> 31) != 0u);
}

// Lights [first, first + count) at the surface the G-buffer holds for `pixel`.
vec3 deferred_light_sum(ivec2 pixel, uint first, uint count) {
    GSample g = read_gbuffer(pixel);
    Object o = objects[g.object];
    Surface s = make_surface(o, material_records[o.info.x].material, g.primitive, g.world, g.normal, g.front);
    vec3 n_visibility = normalize(g.normal) * (g.front ? 1.0 : -1.0);
    return light_sum(s, g.plane_normal, n_visibility, first, count);
}
