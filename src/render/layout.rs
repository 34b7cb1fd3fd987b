//! The five descriptor sets of `plan/bindings.rs` as Vulkan layouts, one pipeline layout
//! over them, the shadow samplers, the texture sampler and the atlas a frame without
//! shadow maps binds.

use crate::plan::bindings;
use crate::vk::{
    Binding, Context, DescriptorPool, DescriptorSetLayout, Image, ImageDesc, ImageUse,
    PipelineLayout, Sampler, SamplerDesc,
};
use crate::Result;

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
        let [scene, frame, targets, draw, texture] = bindings::SETS.each_ref().map(|set| {
            let list: Vec<Binding> = set.bindings.iter().map(|&b| b.into()).collect();
            DescriptorSetLayout::new(ctx, &list, &format!("{} set layout", set.name))
        });
        let (scene, frame, targets) = (scene?, frame?, targets?);
        let (draw, texture) = (draw?, texture?);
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
