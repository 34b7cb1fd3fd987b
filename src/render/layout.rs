//! The five descriptor sets every pipeline sees, split by lifetime (shaders-glsl/include/
//! scene.glsl): set 0 the scene (uploaded once per scene), set 1 the frame (one per frame
//! in flight), set 2 the targets (one per output size), set 3 the draw (a record of the
//! object and one of the view, at dynamic offsets into the frame's record buffers), set 4
//! the draw's kd texture (one set per texture: lavapipe has no descriptor indexing); one
//! pipeline layout over them, the shadow samplers, the texture sampler and the atlas a
//! frame without shadow maps binds.

use crate::vk::{
    Binding, Context, DescriptorPool, DescriptorSetLayout, Image, ImageDesc, ImageUse,
    PipelineLayout, Sampler, SamplerDesc,
};
use crate::Result;

pub const SCENE_BINDINGS: [Binding; 5] = [
    Binding::Storage, // 0 vertices
    Binding::Storage, // 1 indices
    Binding::Storage, // 2 materials
    Binding::Storage, // 3 flat planes (per triangle)
    Binding::Storage, // 4 texture coordinates (per vertex)
];

pub const FRAME_BINDINGS: [Binding; 10] = [
    Binding::Uniform, // 0 frame block
    Binding::Uniform, // 1 lights (MAX_LIGHTS of them)
    Binding::Storage, // 2 objects (deferred steps)
    Binding::Storage, // 3 shadow layers
    Binding::Texture, // 4 shadow atlas
    Binding::Sampler, // 5 compare, nearest
    Binding::Sampler, // 6 compare, linear
    Binding::Storage, // 7 sorted triangles' mesh indices (T4)
    // The atlas again, for reading stored depths (pcss's blocker search): a binding never
    // used with a comparison sampler, as naga (wgpu) requires of an image sampled both ways.
    Binding::Texture, // 8 shadow atlas, depth values
    Binding::Sampler, // 9 no compare, nearest
];

pub const TARGET_BINDINGS: [Binding; 6] = [
    Binding::Texture, // 0 HDR target
    Binding::Texture, // 1 G-buffer a
    Binding::Texture, // 2 G-buffer b
    Binding::Texture, // 3 reflection target (L1 mirrors)
    Binding::Texture, // 4 peel layer (T4 exact)
    Binding::Texture, // 5 encoded image (a window's present pass)
];

pub const DRAW_BINDINGS: [Binding; 2] = [
    Binding::UniformDynamic, // 0 the draw's object and material
    Binding::UniformDynamic, // 1 the view it is seen from
];

/// The texture and its sampler apart (not a combined image sampler, which naga's SPIR-V
/// reader rejects: a wgpu backend takes the same shaders).
pub const TEXTURE_BINDINGS: [Binding; 2] = [
    Binding::Texture, // 0 the kd texture
    Binding::Sampler, // 1 trilinear, repeating
];

pub struct Layouts {
    pub scene: DescriptorSetLayout,
    pub frame: DescriptorSetLayout,
    pub targets: DescriptorSetLayout,
    pub draw: DescriptorSetLayout,
    pub texture: DescriptorSetLayout,
    pub pipeline: PipelineLayout,
    pub pool: DescriptorPool,
    pub shadow_nearest: Sampler,
    pub shadow_linear: Sampler,
    pub texture_sampler: Sampler,
    /// Reads depth values (binding 9): no comparison.
    pub depth_nearest: Sampler,
    /// What a frame without shadow maps binds as its atlas (never rendered into).
    pub no_atlas: Image,
}

impl Layouts {
    pub fn new(ctx: &Context) -> Result<Layouts> {
        let scene = DescriptorSetLayout::new(ctx, &SCENE_BINDINGS, "scene set layout")?;
        let frame = DescriptorSetLayout::new(ctx, &FRAME_BINDINGS, "frame set layout")?;
        let targets = DescriptorSetLayout::new(ctx, &TARGET_BINDINGS, "target set layout")?;
        let draw = DescriptorSetLayout::new(ctx, &DRAW_BINDINGS, "draw set layout")?;
        let texture = DescriptorSetLayout::new(ctx, &TEXTURE_BINDINGS, "texture set layout")?;
        let pipeline = PipelineLayout::new(
            ctx,
            &[&scene, &frame, &targets, &draw, &texture],
            "pipeline layout",
        )?;
        let no_atlas = Image::new(ctx, ImageDesc::shadow_atlas(1, 1), "no shadow atlas")?;
        // SAFETY: the image is a local of this function, alive until one_shot has waited.
        unsafe {
            ctx.one_shot(|cmd| {
                cmd.use_image(
                    &no_atlas,
                    ImageUse::FragmentRead,
                    crate::vk::Contents::Discard,
                )
            })?
        };
        Ok(Layouts {
            scene,
            frame,
            targets,
            draw,
            texture,
            pipeline,
            pool: DescriptorPool::new(ctx),
            shadow_nearest: Sampler::new(ctx, SamplerDesc::shadow_nearest(), "shadow nearest")?,
            shadow_linear: Sampler::new(ctx, SamplerDesc::shadow_linear(), "shadow linear")?,
            texture_sampler: Sampler::new(ctx, SamplerDesc::texture(), "texture sampler")?,
            depth_nearest: Sampler::new(ctx, SamplerDesc::depth_nearest(), "depth nearest")?,
            no_atlas,
        })
    }
}
