//! Pass 1 of every frame: scene depth, and emissive + I_a k_a (L3) in colour. Every later
//! scene pass tests against this depth with EQUAL.

use super::draw_objects;
use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::vk::{Blend, Cmd, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;

pub struct DepthAmbientPass {
    pipeline: Pipeline,
}

impl DepthAmbientPass {
    pub fn new(ctx: &Context, layout: &PipelineLayout, samples: u32) -> Result<DepthAmbientPass> {
        let desc = PipelineDesc::opaque()
            .named("depth + ambient")
            .shaders(shaders::SCENE_VERT, Some(shaders::OPAQUE_FRAG))
            .targets(
                Some(ColorTarget {
                    format: shaders::HDR_FORMAT,
                    blend: Blend::None,
                    write: true,
                }),
                Some(ctx.depth_stencil_format()),
                samples,
            );
        Ok(DepthAmbientPass {
            pipeline: Pipeline::new(ctx, layout, &desc)?,
        })
    }

    pub fn record(&self, cmd: &Cmd, gpu: &GpuScene) {
        draw_objects(cmd, gpu, &self.pipeline, Push::default(), true, |_| true);
    }
}
