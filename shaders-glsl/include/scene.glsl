// The scene as the GPU sees it: std430 mirrors of src/render/gpu.rs (sizes asserted there).
// Set 0 holds everything; every pass includes this file.

struct Light {
    vec4 position_range;        // xyz position (point, spot); w range (3.4e38: none)
    vec4 direction_cos_cutoff;  // xyz unit spot axis / travel direction; w cos(cut-off)
    vec4 intensity_cos_inner;   // rgb I_p; w cos(inner)
    vec4 attenuation;           // c1 c2 c3 of L7; w 1: clamp at 1 (L7), 0: no clamp (L6)
    uvec4 info;                 // x kind, y shadow technique
    uvec4 shadow;               // x first shadow layer, y layers (6: a cube map), z pcf kernel
};

struct Material {
    vec4 ka;
    vec4 kd_shininess;
    vec4 ks_roughness;
    vec4 f0_transmission;
    vec4 emissive_ior;
    vec4 filter_color;
    uvec4 info;                 // x brdf, y flags (bit 0 two-sided, bit 1 mirror)
};

struct Object {
    mat4 model;
    mat4 normal_matrix;         // inverse transpose of the model's 3x3, in a mat4
    uvec4 info;                 // x material, y shading, z first index, w base vertex
    uvec4 flags;                // x 1 when det(model) < 0 (windings flip in the world)
};

struct ShadowLayer {
    mat4 view_proj;             // world -> light clip space of this layer
    vec4 params;                // x uv scale (map size / atlas size), y map size,
                                // z texel world size per unit depth (perspective) or absolute (ortho),
                                // w 1 perspective, 0 orthographic
};

layout(std140, set = 0, binding = 0) uniform FrameBlock {
    mat4 view_proj;
    vec4 camera_position;
    vec4 ambient;               // rgb I_a
    uvec4 counts;               // x lights, y debug mode, z debug light
} frame;

layout(std430, set = 0, binding = 1) readonly buffer Objects { Object objects[]; };
layout(std430, set = 0, binding = 2) readonly buffer Materials { Material materials[]; };
layout(std140, set = 0, binding = 3) uniform Lights { Light lights[MAX_LIGHTS]; };
// Every mesh's vertices, 6 floats each (position, normal), and indices: flat and Gouraud
// shading fetch their triangle's corners by gl_PrimitiveID.
layout(std430, set = 0, binding = 4) readonly buffer Vertices { float vertex_data[]; };
layout(std430, set = 0, binding = 5) readonly buffer Indices { uint index_data[]; };
layout(std430, set = 0, binding = 6) readonly buffer ShadowLayers { ShadowLayer shadow_layers[]; };

// Per-draw constants: which lights a lighting pass loops over, which shadow layer a
// depth pass renders.
layout(push_constant) uniform Push {
    uint first_light;
    uint light_count;
    uint shadow_layer;
    uint mode;
} pc;
