//! One frame, in order (DESIGN.md "One frame"):
//! 1. shadow-map depth passes for the lights that use maps;
//! 2. depth + ambient/emissive of the opaque scene;
//! 3. one additive lighting pass for every light that needs no stencil;
//! 4. per volume light: stencil counts, then that light's pass where the count is 0;
//! 5. resolve, tone map and encode; copy to the host.

use super::gpu_scene::GpuScene;
use super::passes::lighting::LightingOutput;
use super::{DebugView, RenderOptions, RenderOutput, Renderer, Stats};
use crate::config::code;
use crate::scene::Scene;
use crate::vk::{attachment, raw, Cmd, ImageBarrier};
use crate::Result;
use std::time::Instant;

impl Renderer {
    /// Records, submits and waits for one frame of an uploaded scene.
    pub fn draw(
        &mut self,
        scene: &Scene,
        gpu: &mut GpuScene,
        options: &RenderOptions,
    ) -> Result<RenderOutput> {
        let started = Instant::now();
        let debug_gpu_light = gpu.gpu_light.get(options.debug_light).copied().unwrap_or(0);
        let debug_mode = match options.debug {
            Some(DebugView::Normals) => code::DEBUG_NORMALS,
            Some(DebugView::ShadowMask) => code::DEBUG_SHADOW_MASK,
            _ => code::DEBUG_NONE,
        };
        gpu.set_debug(debug_mode, debug_gpu_light);
        let passes = &self.passes[&scene.render.msaa];
        let shadow_map = &self.shadow_map;
        let timestamps = &mut self.timestamps;
        let (tonemap, encoding) = match options.debug {
            // Diagnostic images are plain values: no tone curve, no gamma.
            Some(_) => (crate::scene::Tonemap::Clamp, crate::scene::Encoding::Linear),
            None => (scene.render.tonemap, scene.render.encoding),
        };
        let record = |cmd: &Cmd| {
            timestamps.reset(cmd);
            timestamps.mark(cmd, "start");
            shadow_map.record(cmd, gpu, timestamps);

            let t = &gpu.targets;
            cmd.barriers(&[
                ImageBarrier {
                    image: &t.hdr,
                    src_stage: raw::PipelineStageFlags2::FRAGMENT_SHADER,
                    src_access: raw::AccessFlags2::NONE,
                    dst_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    dst_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE
                        | raw::AccessFlags2::COLOR_ATTACHMENT_READ,
                    old_layout: raw::ImageLayout::UNDEFINED,
                    new_layout: raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                },
                ImageBarrier {
                    image: &t.depth,
                    src_stage: raw::PipelineStageFlags2::LATE_FRAGMENT_TESTS
                        | raw::PipelineStageFlags2::COPY,
                    src_access: raw::AccessFlags2::NONE,
                    dst_stage: raw::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                        | raw::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
                    dst_access: raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE
                        | raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ,
                    old_layout: raw::ImageLayout::UNDEFINED,
                    new_layout: raw::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                },
            ]);
            let bg = scene.render.background;
            let background = if options.debug.is_some() {
                [0.0; 4]
            } else {
                [bg.x, bg.y, bg.z, 1.0]
            };
            let color = attachment(
                t.hdr.view,
                raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                raw::AttachmentLoadOp::CLEAR,
                raw::AttachmentStoreOp::STORE,
                raw::ClearValue {
                    color: raw::ClearColorValue {
                        float32: background,
                    },
                },
            );
            // Depth and stencil live only during this rendering: cleared on load, not stored
            // (the stencil debug view is the exception: it reads the counts back).
            let keep_stencil = options.debug == Some(DebugView::Stencil);
            let depth = attachment(
                t.depth.view,
                raw::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                raw::AttachmentLoadOp::CLEAR,
                if keep_stencil {
                    raw::AttachmentStoreOp::STORE
                } else {
                    raw::AttachmentStoreOp::DONT_CARE
                },
                raw::ClearValue {
                    depth_stencil: raw::ClearDepthStencilValue {
                        depth: 1.0,
                        stencil: 0,
                    },
                },
            );
            cmd.begin_rendering(t.hdr.extent(), Some(color), Some(depth), true);
            passes.depth_ambient.record(cmd, gpu);
            timestamps.mark(cmd, "depth + ambient");
            match options.debug {
                Some(DebugView::Normals) => {}
                Some(DebugView::ShadowMask) => {
                    if debug_gpu_light < gpu.plain_lights {
                        passes.lighting.record(
                            cmd,
                            gpu,
                            debug_gpu_light,
                            1,
                            false,
                            LightingOutput::ShadowMask,
                        );
                    }
                }
                _ => {
                    if gpu.plain_lights > 0 {
                        passes.lighting.record(
                            cmd,
                            gpu,
                            0,
                            gpu.plain_lights,
                            false,
                            LightingOutput::Lit,
                        );
                        timestamps.mark(
                            cmd,
                            format!("lighting: {} lights in one pass", gpu.plain_lights),
                        );
                    }
                }
            }
            cmd.end_rendering();

            cmd.barriers(&[
                ImageBarrier {
                    image: &t.hdr,
                    src_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    src_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                    dst_stage: raw::PipelineStageFlags2::FRAGMENT_SHADER,
                    dst_access: raw::AccessFlags2::SHADER_SAMPLED_READ,
                    old_layout: raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    new_layout: raw::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                },
                ImageBarrier {
                    image: &t.encoded,
                    src_stage: raw::PipelineStageFlags2::COPY,
                    src_access: raw::AccessFlags2::NONE,
                    dst_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    dst_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                    old_layout: raw::ImageLayout::UNDEFINED,
                    new_layout: raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                },
            ]);
            let encoded = attachment(
                t.encoded.view,
                raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                raw::AttachmentLoadOp::DONT_CARE,
                raw::AttachmentStoreOp::STORE,
                raw::ClearValue::default(),
            );
            cmd.begin_rendering(t.encoded.extent(), Some(encoded), None, false);
            passes.encode.record(cmd, gpu, tonemap, encoding);
            cmd.end_rendering();
            cmd.barriers(&[ImageBarrier {
                image: &t.encoded,
                src_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                src_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                dst_stage: raw::PipelineStageFlags2::COPY,
                dst_access: raw::AccessFlags2::TRANSFER_READ,
                old_layout: raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                new_layout: raw::ImageLayout::TRANSFER_SRC_OPTIMAL,
            }]);
            cmd.copy_image_to_buffer(&t.encoded, raw::ImageAspectFlags::COLOR, &t.readback);
            cmd.host_read_barrier();
            timestamps.mark(cmd, "encode + copy");
        };
        self.recorder.submit_and_wait(record)?;
        let frame_ms = started.elapsed().as_secs_f64() * 1e3;

        let bytes = gpu.targets.readback.mapped();
        let pixels = bytes.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
        let stats = Stats {
            gpu_ms: self
                .timestamps
                .read()?
                .into_iter()
                .map(|(l, ns)| (l, ns * 1e-6))
                .collect(),
            cpu_ms: vec![("frame (record + submit + wait)".into(), frame_ms)],
            counts: vec![
                ("objects".into(), gpu.draws.len() as u64),
                ("lights".into(), scene.lights.len() as u64),
            ],
        };
        Ok(RenderOutput {
            width: gpu.width,
            height: gpu.height,
            pixels,
            stats,
        })
    }
}
