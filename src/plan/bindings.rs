//! The descriptor layout every pipeline sees, described once: five sets split by lifetime
//! (shaders-glsl/include/scene.glsl), set 0 the scene (uploaded once per scene), set 1 the
//! frame (one per frame in flight), set 2 the targets (one per output size), set 3 the draw
//! (a record of the object and one of the view, at dynamic offsets into the frame's record
//! buffers), set 4 the draw's kd texture (one set per texture: lavapipe has no descriptor
//! indexing). Each backend makes its layouts from [`SETS`] (ash: render/layout.rs, wgpu:
//! wgpu_backend/layouts.rs); the GLSL keeps its own declarations, which a unit test holds to
//! this description (plan/tests/bindings.rs).

use super::gpu_layout::{GpuDraw, GpuView};

/// What one binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    /// A storage buffer, read only (`readonly buffer`).
    Storage,
    /// A uniform block.
    Uniform,
    /// A uniform block of `size` bytes at an offset given when the set is bound: one record
    /// of a buffer of records (per draw, per view).
    Record { size: usize },
    /// A sampled image without a sampler (`texture2D`, naga-friendly: no combined image
    /// sampler, which naga's SPIR-V reader rejects).
    Texture(Texture),
    /// A sampler (`sampler` or `samplerShadow`).
    Sampler(Sampler),
}

/// What a texture binding holds and how it is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Texture {
    /// The shadow atlas, compared against depths (`texture2DArray` with a `samplerShadow`).
    DepthArray,
    /// The shadow atlas read as depth values (pcss's blocker search): a binding never used
    /// with a comparison sampler, as naga (wgpu) requires of an image sampled both ways.
    DepthValuesArray,
    /// A float target of the frame's samples (`texture2D`, `texture2DMS` at 4 samples),
    /// fetched: the HDR and reflection targets.
    FrameFloat,
    /// A 1-sample float target, fetched: the peel layer.
    Float,
    /// A 1-sample array of float layers, fetched (`texture2DArray`): the glass-lit mask.
    FloatArray,
    /// 32-bit unsigned words, fetched (`utexture2D`): the G-buffer, the encoded image.
    Uint,
    /// A colour texture, filtered (the kd texture).
    Filtered,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    /// Depth comparison (`samplerShadow`).
    Compare,
    /// Nearest, no comparison.
    Nearest,
    /// Trilinear, repeating.
    Filtering,
}

/// One set's bindings, numbered by their position.
pub struct SetLayout {
    pub name: &'static str,
    pub bindings: &'static [Binding],
}

pub const SCENE_SET: SetLayout = SetLayout {
    name: "scene",
    bindings: &[
        Binding::Storage, // 0 vertices
        Binding::Storage, // 1 indices
        Binding::Storage, // 2 materials
        Binding::Storage, // 3 flat planes (per triangle)
        Binding::Storage, // 4 texture coordinates (per vertex)
        Binding::Storage, // 5 the environment light (plan/environment.rs)
    ],
};

pub const FRAME_SET: SetLayout = SetLayout {
    name: "frame",
    bindings: &[
        Binding::Uniform,                            // 0 frame block
        Binding::Uniform,                            // 1 lights (MAX_LIGHTS of them)
        Binding::Storage,                            // 2 objects
        Binding::Storage,                            // 3 shadow layers
        Binding::Texture(Texture::DepthArray),       // 4 shadow atlas
        Binding::Sampler(Sampler::Compare),          // 5 compare, nearest
        Binding::Sampler(Sampler::Compare),          // 6 compare, linear
        Binding::Storage,                            // 7 sorted triangles' mesh indices (T4)
        Binding::Texture(Texture::DepthValuesArray), // 8 shadow atlas, depth values
        Binding::Sampler(Sampler::Nearest),          // 9 no compare, nearest
    ],
};

pub const TARGET_SET: SetLayout = SetLayout {
    name: "target",
    bindings: &[
        Binding::Texture(Texture::FrameFloat), // 0 HDR target
        Binding::Texture(Texture::Uint),       // 1 G-buffer a
        Binding::Texture(Texture::Uint),       // 2 G-buffer b
        Binding::Texture(Texture::FrameFloat), // 3 reflection target (L1 mirrors)
        Binding::Texture(Texture::Float),      // 4 peel layer (T4 exact)
        Binding::Texture(Texture::FloatArray), // 5 glass-lit mask (shadows on glass)
        Binding::Texture(Texture::Uint),       // 6 encoded image (a window's present pass)
    ],
};

/// Set 2's binding the present pass reads: only a window's frames (the ash backend's) have it.
pub const PRESENT_BINDING: usize = 6;

pub const DRAW_SET: SetLayout = SetLayout {
    name: "draw",
    bindings: &[
        // 0 the draw's object and material
        Binding::Record {
            size: std::mem::size_of::<GpuDraw>(),
        },
        // 1 the view it is seen from
        Binding::Record {
            size: std::mem::size_of::<GpuView>(),
        },
    ],
};

pub const TEXTURE_SET: SetLayout = SetLayout {
    name: "texture",
    bindings: &[
        Binding::Texture(Texture::Filtered),  // 0 the kd texture
        Binding::Sampler(Sampler::Filtering), // 1 trilinear, repeating
    ],
};

/// Sets 0 to 4 in order.
pub const SETS: [SetLayout; 5] = [SCENE_SET, FRAME_SET, TARGET_SET, DRAW_SET, TEXTURE_SET];
