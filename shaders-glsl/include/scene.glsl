// The scene as the GPU sees it: mirrors of src/plan/gpu_layout.rs (sizes asserted there).
// Every member is a vec4, uvec4 or mat4, so std140 and std430 agree on the offsets.
// Set 0: the scene (uploaded once per scene); set 1: the frame (one per frame in flight);
// set 2: the targets (one per output size); set 3: the draw, one record of the object drawn
// and one of the view it is seen from, bound at dynamic offsets per draw; set 4: the draw's
// kd texture (kd_texture.glsl). Every shader includes this file.
//
// Why records at dynamic offsets: llvmpipe (Mesa 22.3) loads uniform data at an address
// made of constants and push constants once for all lanes, but reads a storage buffer lane
// by lane, whatever the index. A draw's object and material and its view are the same for
// every pixel, so they come from uniform blocks; the storage buffers (objects, materials)
// serve the deferred steps, whose surfaces differ per pixel.
//
// `DRAW_BY_INSTANCE` (the wgpu backend's default builds, build.rs `WGPU_BY_INSTANCE_BUILDS`,
// and the ash backend's shadow-map casters, shadow_depth.vert): the way wgpu code finds
// per-object data without a bind group per draw, and a vertex-only pass's cheapest one (a
// storage buffer read per vertex, not per pixel). `draw.object` is
// `objects[i]` and `draw.material` is `material_records[objects[i].info.x].material`, where i is the draw's
// instance (each draw is issued with instances object..object + 1), and set 3 binding 0 is
// not read: the backend binds set 3 once per pass, for the view. The contract for a shader
// built with the macro:
// - a vertex shader calls `write_draw_instance()` in main (a no-op in every other build),
//   which passes gl_InstanceIndex to the fragment stage as a flat varying at location
//   DRAW_INSTANCE_LOCATION (the shader must use no other varying there);
// - `VERTEX_STAGE` is defined in the builds of vertex shaders (build.rs, or the shader
//   itself; the varying is an output there, an input of the fragment stage);
// - a geometry stage would have to pass the varying on (the wgpu backend has none).

struct Light {
    vec4 position_range;        // xyz position (point, spot); w range (3.4e38: none)
    vec4 direction_cos_cutoff;  // xyz unit spot axis / travel direction; w cos(cut-off)
    vec4 intensity_cos_inner;   // rgb I_p; w cos(inner)
    vec4 attenuation;           // c1 c2 c3 of L7 (L6: 0 0 1)
    uvec4 info;                 // x kind (LIGHT_*), y shadow technique (SHADOW_*), z ATTENUATION_*,
                                // w the bits of the extra normal offset (texels, f32)
    uvec4 shadow;               // x first shadow layer, y layers (6: a cube map), z pcf kernel,
                                // w the bits of the extra depth bias (f32)
};

struct Material {
    vec4 ka;
    vec4 kd_shininess;
    vec4 ks_roughness;
    vec4 f0_transmission;
    vec4 emissive_ior;
    vec4 filter_color;          // rgb O_t (T3); w the coverage factor (glTF's alpha)
    uvec4 info;                 // x brdf, y flags (bit 0 two-sided, bit 1 mirror, bit 2 kd texture,
                                // bit 3 an alpha cut-off, bit 4 k_t from the texture's alpha),
                                // z its index in `material_records`, w the cut-off's bits (f32)
};

// An element of the materials buffer: the material and, for the microfacet models, L11's
// energy tables at its roughness (src/plan/gpu_layout.rs `GpuEnergyRow`): [A, C] at each
// of the ENERGY_MU_NODES N.V nodes, then [A_avg, C_avg]. lighting.glsl reads the pairs it
// needs from the buffer itself, never a copy of the row (llvmpipe would index a copy per
// lane through memory). std430 only: the draw records hold the Material alone.
struct MaterialRecord {
    Material material;
    vec2 energy[ENERGY_MU_NODES + 2];
};

struct Object {
    mat4 model;
    mat4 normal_matrix;         // inverse transpose of the model's 3x3, in a mat4
    uvec4 info;                 // x material, y shading, z first index, w base vertex
    uvec4 flags;                // x 1 when det(model) < 0 (windings flip), y 1 when it casts shadows,
                                // z its index in `objects`
};

struct ShadowLayer {
    mat4 view_proj;             // world -> light clip space of this layer
    vec4 params;                // x uv scale (map size / atlas size), y map size,
                                // z texel world size per unit depth (perspective) or absolute (ortho),
                                // w 1 perspective, 0 orthographic
};

// Every mesh's vertices, 6 floats each (position, normal), and indices: Gouraud shading
// fetches its triangle's corners by gl_PrimitiveID. Flat shading (S1) fetches the
// triangle's flat plane, 6 floats per triangle in index order: its polygon's centroid and
// unit Newell normal in object space (src/plan/scene_data.rs).
layout(std430, set = 0, binding = 0) readonly buffer Vertices { float vertex_data[]; };
layout(std430, set = 0, binding = 1) readonly buffer Indices { uint index_data[]; };
layout(std430, set = 0, binding = 2) readonly buffer Materials { MaterialRecord material_records[]; };
layout(std430, set = 0, binding = 3) readonly buffer FlatPlanes { float flat_plane_data[]; };
// Every mesh's texture coordinates, 2 floats a vertex indexed like vertex_data (kd_texture.glsl).
layout(std430, set = 0, binding = 4) readonly buffer Uvs { float uv_data[]; };
// The environment light's tables and each material's row (src/plan/environment.rs; read by
// environment.glsl where OUTPUT_ENVIRONMENT).
layout(std430, set = 0, binding = 5) readonly buffer EnvironmentData { vec4 environment_data[]; };

layout(std140, set = 1, binding = 0) uniform FrameBlock {
    vec4 ambient;               // rgb I_a (L3); w 2^exposure ([render] exposure, encode.glsl)
    uvec4 info;                 // x lights, y planar_darken's bits (darken.frag)
} frame;
layout(std140, set = 1, binding = 1) uniform Lights { Light lights[MAX_LIGHTS]; };
layout(std430, set = 1, binding = 2) readonly buffer Objects { Object objects[]; };
layout(std430, set = 1, binding = 3) readonly buffer ShadowLayers { ShadowLayer shadow_layers[]; };
// T4 `sort = "triangles"`: per triangle of the frame's sorted draws, its index in its mesh.
layout(std430, set = 1, binding = 7) readonly buffer SortedTriangles { uint sorted_triangle_data[]; };

#ifdef DRAW_BY_INSTANCE
// After the per-vertex terms' locations (2 .. 2 + 2 * TERM_SLOTS, vertex_terms.glsl) and
// below 16, the fewest inter-stage locations a wgpu adapter has.
#define DRAW_INSTANCE_LOCATION 15
#ifdef VERTEX_STAGE
layout(location = DRAW_INSTANCE_LOCATION) flat out uint v_draw_instance;
uint draw_instance() {
    return uint(gl_InstanceIndex);
}
void write_draw_instance() {
    v_draw_instance = uint(gl_InstanceIndex);
}
#else
layout(location = DRAW_INSTANCE_LOCATION) flat in uint v_draw_instance;
uint draw_instance() {
    return v_draw_instance;
}
#endif
// What DrawBlock holds, from the storage buffers: the draw's object and its material.
struct DrawRecord {
    Object object;
    Material material;
};
DrawRecord draw_record() {
    Object o = objects[draw_instance()];
    return DrawRecord(o, material_records[o.info.x].material);
}
#define draw draw_record()
#else
layout(std140, set = 3, binding = 0) uniform DrawBlock {
    Object object;
    Material material;          // the object's
} draw;
// Nothing to pass on: a macro, so that these builds are the same as without the call.
#define write_draw_instance()
#endif
layout(std140, set = 3, binding = 1) uniform ViewBlock {
    mat4 view_proj;             // world -> clip space
    vec4 eye;                   // xyz: V points toward it
    vec4 clip_plane;            // dot(clip_plane, (p, 1)) < 0 is clipped
    vec4 clip_plane_2;          // a second one: planar-shadow views only (planar.vert)
    mat4 clip_to_world;         // view_proj's inverse (background.vert)
} view;

// Per-step constants: the lights a lighting step loops over; per transparent draw, where
// its triangles come from (src/plan/gpu_layout.rs `Push`).
layout(push_constant) uniform Push {
    uint first_light;
    uint light_count;
    uint sorted_triangles;
#ifdef VOLUME_PUSH
    // volume.vert only (src/plan/gpu_layout.rs `VolumePush`): D3's far plane (n, h).
    uint volume_bounded;
    vec4 volume_far_plane;
#endif
} pc;

// The mesh triangle of a draw's primitive `p`: the same, unless the draw's triangles were
// sorted far to near (T4) into the frame's list.
uint mesh_triangle(uint p) {
    return pc.sorted_triangles == 0u ? p : sorted_triangle_data[pc.sorted_triangles - 1u + p];
}
