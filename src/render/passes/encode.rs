//! The last pass: average the samples of the linear HDR target (msaa = 4), tone map,
//! clamp and encode (INTERFACE.md) into exact 8-bit integers.

use crate::config::code;
use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::scene::{Encoding, Tonemap};
use crate::vk::{Blend, Cmd, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;

pub struct EncodePass {
    pipeline: Pipeline,
}

impl EncodePass {
    pub fn new(ctx: &Context, layout: &PipelineLayout, samples: u32) -> Result<EncodePass> {
        let fragment = if samples == 4 {
            shaders::ENCODE_MS_FRAG
        } else {
            shaders::ENCODE_FRAG
        };
        let desc = PipelineDesc::fullscreen()
            .named("encode")
            .shaders(shaders::FULLSCREEN_VERT, Some(fragment))
            .targets(
                Some(ColorTarget {
                    format: shaders::ENCODED_FORMAT,
                    blend: Blend::None,
                    write: true,
                }),
                None,
                1,
            );
        Ok(EncodePass {
            pipeline: Pipeline::new(ctx, layout, &desc)?,
        })
    }

    pub fn record(&self, cmd: &Cmd, gpu: &GpuScene, tonemap: Tonemap, encoding: Encoding) {
        let tonemap = match tonemap {
            Tonemap::Clamp => code::TONEMAP_CLAMP,
            Tonemap::Reinhard => code::TONEMAP_REINHARD,
            Tonemap::Aces => code::TONEMAP_ACES,
        };
        let encoding = match encoding {
            Encoding::Srgb => code::ENCODING_SRGB,
            Encoding::Linear => code::ENCODING_LINEAR,
        };
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_set(&self.pipeline, 0, &gpu.set);
        cmd.push(
            &self.pipeline,
            &Push {
                mode: tonemap | encoding << 8,
                ..Push::default()
            },
        );
        cmd.set_faces(true, false);
        cmd.draw(3);
    }
}
