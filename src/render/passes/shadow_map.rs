//! D2 pass 1: the scene's casters rendered into each shadow-map layer from its light.
//! Depth only, depth clamp on (casters nearer than the light's near plane still write),
//! slope-scaled bias, no culling: every caster triangle blocks light whichever side faces
//! the light.

use super::draw_objects;
use crate::config::{SHADOW_MAP_DEPTH_BIAS_CONSTANT, SHADOW_MAP_DEPTH_BIAS_SLOPE};
use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::vk::{
    attachment, raw, Cmd, Context, ImageBarrier, Pipeline, PipelineDesc, PipelineLayout, Timestamps,
};
use crate::Result;

pub struct ShadowMapPass {
    pipeline: Pipeline,
}

impl ShadowMapPass {
    pub fn new(ctx: &Context, layout: &PipelineLayout) -> Result<ShadowMapPass> {
        let desc =
            PipelineDesc::shadow_depth(SHADOW_MAP_DEPTH_BIAS_CONSTANT, SHADOW_MAP_DEPTH_BIAS_SLOPE)
                .shaders(shaders::SHADOW_DEPTH_VERT, None)
                .targets(None, Some(shaders::SHADOW_FORMAT), 1);
        Ok(ShadowMapPass {
            pipeline: Pipeline::new(ctx, layout, &desc)?,
        })
    }

    /// Renders every layer, then hands the atlas to the fragment shaders.
    pub fn record(&self, cmd: &Cmd, gpu: &GpuScene, timestamps: &mut Timestamps) {
        if gpu.layer_jobs.is_empty() {
            return;
        }
        let atlas = &gpu.atlas;
        cmd.barriers(&[ImageBarrier {
            image: atlas,
            src_stage: raw::PipelineStageFlags2::FRAGMENT_SHADER,
            src_access: raw::AccessFlags2::NONE,
            dst_stage: raw::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                | raw::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            dst_access: raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE
                | raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ,
            old_layout: raw::ImageLayout::UNDEFINED,
            new_layout: raw::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
        }]);
        for (layer, job) in gpu.layer_jobs.iter().enumerate() {
            let depth = attachment(
                atlas.layer_views[layer],
                raw::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
                raw::AttachmentLoadOp::CLEAR,
                raw::AttachmentStoreOp::STORE,
                raw::ClearValue {
                    depth_stencil: raw::ClearDepthStencilValue {
                        depth: 1.0,
                        stencil: 0,
                    },
                },
            );
            cmd.begin_rendering(
                raw::Extent2D {
                    width: job.size,
                    height: job.size,
                },
                None,
                Some(depth),
                false,
            );
            let push = Push {
                shadow_layer: layer as u32,
                ..Push::default()
            };
            draw_objects(cmd, gpu, &self.pipeline, push, false, |d| d.casts_shadows);
            cmd.end_rendering();
            timestamps.mark(
                cmd,
                format!("shadow map: light {} layer {layer}", job.scene_light),
            );
        }
        cmd.barriers(&[ImageBarrier {
            image: atlas,
            src_stage: raw::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                | raw::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            src_access: raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
            dst_stage: raw::PipelineStageFlags2::FRAGMENT_SHADER,
            dst_access: raw::AccessFlags2::SHADER_SAMPLED_READ,
            old_layout: raw::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            new_layout: raw::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }]);
    }
}
