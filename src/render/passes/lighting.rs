//! The additive lighting passes (L9 summed over lights): depth EQUAL against pass 1,
//! blending ONE + ONE. The lights that need no stencil (none, map, pcf) are looped in one
//! fragment shader, one pass for all; a volume or planar light gets a pass of its own,
//! drawn where the stencil's count bits are 0.

use super::draw_objects;
use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::vk::{Blend, Cmd, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;

pub struct LightingPass {
    plain: Pipeline,
    stencilled: Pipeline,
}

/// What a lighting pass writes: lit colour, or visibility as grey (the shadow-mask view).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightingOutput {
    Lit = 0,
    ShadowMask = 1,
}

impl LightingPass {
    pub fn new(ctx: &Context, layout: &PipelineLayout, samples: u32) -> Result<LightingPass> {
        let color = Some(ColorTarget {
            format: shaders::HDR_FORMAT,
            blend: Blend::Additive,
            write: true,
        });
        let ds = Some(ctx.depth_stencil_format());
        let plain = PipelineDesc::additive_light()
            .named("lighting")
            .shaders(shaders::SCENE_VERT, Some(shaders::LIGHTING_FRAG))
            .targets(color, ds, samples);
        let stencilled = PipelineDesc::additive_light_stencilled()
            .named("lighting, stencil = 0")
            .shaders(shaders::SCENE_VERT, Some(shaders::LIGHTING_FRAG))
            .targets(color, ds, samples);
        Ok(LightingPass {
            plain: Pipeline::new(ctx, layout, &plain)?,
            stencilled: Pipeline::new(ctx, layout, &stencilled)?,
        })
    }

    /// Adds GPU lights `first..first + count`; `stencilled` restricts to stencil-lit pixels.
    pub fn record(
        &self,
        cmd: &Cmd,
        gpu: &GpuScene,
        first: u32,
        count: u32,
        stencilled: bool,
        output: LightingOutput,
    ) {
        let pipeline = if stencilled {
            &self.stencilled
        } else {
            &self.plain
        };
        let push = Push {
            first_light: first,
            light_count: count,
            shadow_layer: 0,
            mode: output as u32,
        };
        draw_objects(cmd, gpu, pipeline, push, true, |_| true);
    }
}
