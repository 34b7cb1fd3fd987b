//! D3 pass 2: one light's shadow volumes into the stencil's count bits.
//!
//! Inside the frame's one dynamic rendering (colour HDR + depth-stencil, depth already
//! written by pass 1): zero the count bits (a masked full-screen draw, since
//! vkCmdClearAttachments would wipe the planar and mirror bits too), then draw every
//! caster's volume with depth test LESS, no depth or colour writes, cull none, and the
//! two-sided stencil ops of `PipelineDesc::stencil_volume_depth_fail` (or depth-pass
//! when `auto` proved it exact). The light's own lighting pass follows with stencil
//! EQUAL 0 (`lighting.rs`).

use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::render::volumes::{LightVolumes, Volumes};
use crate::vk::{Blend, Cmd, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;

pub struct ShadowVolumePass {
    clear_counts: Pipeline,
    depth_fail: Pipeline,
    depth_pass: Pipeline,
}

impl ShadowVolumePass {
    pub fn new(ctx: &Context, layout: &PipelineLayout, samples: u32) -> Result<ShadowVolumePass> {
        // Colour is attached (the rendering's) but never written by these pipelines.
        let color = Some(ColorTarget {
            format: shaders::HDR_FORMAT,
            blend: Blend::None,
            write: false,
        });
        let ds = Some(ctx.depth_stencil_format());
        let build = |desc: PipelineDesc, vs| {
            Pipeline::new(
                ctx,
                layout,
                &desc.shaders(vs, None).targets(color, ds, samples),
            )
        };
        Ok(ShadowVolumePass {
            clear_counts: build(
                PipelineDesc::stencil_clear_counts(),
                shaders::FULLSCREEN_VERT,
            )?,
            depth_fail: build(
                PipelineDesc::stencil_volume_depth_fail(),
                shaders::VOLUME_VERT,
            )?,
            depth_pass: build(
                PipelineDesc::stencil_volume_depth_pass(),
                shaders::VOLUME_VERT,
            )?,
        })
    }

    /// Leaves in the count bits, per pixel (per sample with msaa), the signed number of
    /// volume surfaces between the visible surface and the light.
    pub fn record(
        &self,
        cmd: &Cmd,
        gpu: &GpuScene,
        volumes: &Volumes,
        light: &LightVolumes,
        clear_first: bool,
    ) {
        if clear_first {
            cmd.bind_pipeline(&self.clear_counts);
            cmd.set_faces(true, false);
            cmd.draw(3);
        }
        let pipeline = if light.depth_pass {
            &self.depth_pass
        } else {
            &self.depth_fail
        };
        cmd.bind_pipeline(pipeline);
        cmd.bind_set(pipeline, 0, &gpu.set);
        cmd.push(
            pipeline,
            &Push {
                first_light: gpu.gpu_light[light.scene_light],
                light_count: 1,
                ..Push::default()
            },
        );
        cmd.bind_vertex_buffer(&volumes.vertices);
        cmd.bind_index_buffer(&volumes.indices, 0);
        for d in &light.draws {
            // Both faces count; a mirroring model flips which winding is front.
            cmd.set_faces(true, d.mirrored);
            cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object);
        }
    }
}
