//! One frame, in order (DESIGN.md "One frame"):
//! 1. shadow-map depth passes for the lights that use maps;
//! 2. depth + ambient/emissive of the opaque scene;
//! 3. one additive lighting pass for every light that needs no stencil;
//! 4. per volume light: its volumes into the stencil counts, then its lighting pass where
//!    the count is 0;
//! 5. resolve, tone map and encode; copy to the host.

use super::gpu_scene::GpuScene;
use super::passes::lighting::{LightSet, LightingOutput};
use super::{DebugView, Passes, RenderOptions, RenderOutput, Renderer, Stats};
use crate::config::{code, STENCIL_VOLUME_COUNT_MASK};
use crate::scene::{Encoding, Scene, Tonemap};
use crate::vk::{attachment, raw, Buffer, BufferDesc, Cmd, ImageBarrier, Timestamps};
use crate::Result;
use std::time::Instant;

impl Renderer {
    /// The frame's lighting passes, with their shader variants built (a no-op after the
    /// first frame: `prepare` already built the variants of a frame without debug views).
    pub(super) fn plan_lighting(
        &mut self,
        gpu: &GpuScene,
        options: &RenderOptions,
    ) -> Result<FramePlan> {
        let plan = FramePlan::new(gpu, options);
        let passes = self
            .passes
            .get_mut(&gpu.targets.samples)
            .expect("passes are built by prepare");
        passes
            .lighting
            .prepare(&self.ctx, &self.pipeline_layout, gpu, &plan.sets())?;
        Ok(plan)
    }

    /// Records, submits and waits for one frame of an uploaded scene.
    pub fn draw(
        &mut self,
        scene: &Scene,
        gpu: &mut GpuScene,
        options: &RenderOptions,
    ) -> Result<RenderOutput> {
        let started = Instant::now();
        if let Some(v) = gpu.volumes.as_mut() {
            v.update(scene);
        }
        let extract_ms = started.elapsed().as_secs_f64() * 1e3;
        let debug_gpu_light = gpu.gpu_light.get(options.debug_light).copied().unwrap_or(0);
        let debug_mode = match options.debug {
            Some(DebugView::Normals) => code::DEBUG_NORMALS,
            Some(DebugView::ShadowMask) => code::DEBUG_SHADOW_MASK,
            _ => code::DEBUG_NONE,
        };
        gpu.set_debug(debug_mode, debug_gpu_light);
        let stencil_readback = match options.debug {
            Some(DebugView::Stencil) => Some(Buffer::new(
                &self.ctx,
                BufferDesc::readback(gpu.width as u64 * gpu.height as u64),
                "stencil readback",
            )?),
            _ => None,
        };
        let plan = self.plan_lighting(gpu, options)?;
        let passes = &self.passes[&gpu.targets.samples];
        let shadow_map = &self.shadow_map;
        let timestamps = &mut self.timestamps;
        let gpu = &*gpu;
        self.recorder.submit_and_wait(|cmd| {
            timestamps.reset(cmd);
            timestamps.mark(cmd, "start");
            shadow_map.record(cmd, gpu, timestamps);
            record_scene(cmd, scene, gpu, passes, &plan, options, timestamps);
            if let Some(buffer) = &stencil_readback {
                copy_stencil(cmd, gpu, buffer);
            }
            // Diagnostic images are plain values: no tone curve, no gamma.
            let (tonemap, encoding) = match options.debug {
                Some(_) => (Tonemap::Clamp, Encoding::Linear),
                None => (scene.render.tonemap, scene.render.encoding),
            };
            record_encode(cmd, gpu, passes, tonemap, encoding);
            timestamps.mark(cmd, "encode + copy");
        })?;
        let frame_ms = started.elapsed().as_secs_f64() * 1e3;

        let pixels = match &stencil_readback {
            Some(buffer) => buffer
                .mapped()
                .iter()
                .map(|s| [(64 * (*s as u32 & STENCIL_VOLUME_COUNT_MASK)).min(255) as u8; 3])
                .collect(),
            None => gpu
                .targets
                .readback
                .mapped()
                .chunks_exact(4)
                .map(|p| [p[0], p[1], p[2]])
                .collect(),
        };
        let mut stats = Stats {
            gpu_ms: self
                .timestamps
                .read()?
                .into_iter()
                .map(|(l, ns)| (l, ns * 1e-6))
                .collect(),
            cpu_ms: vec![
                ("shadow-volume extraction".into(), extract_ms),
                ("frame (extract + record + submit + wait)".into(), frame_ms),
            ],
            counts: vec![
                ("objects".into(), gpu.draws.len() as u64),
                ("lights".into(), scene.lights.len() as u64),
            ],
        };
        for lv in gpu.volumes.iter().flat_map(|v| &v.lights) {
            let l = lv.scene_light;
            stats
                .cpu_ms
                .push((format!("light {l}: volume extraction"), lv.extract_ms));
            stats.counts.push((
                format!("light {l}: silhouette edges"),
                lv.silhouette_edges as u64,
            ));
            stats.counts.push((
                format!("light {l}: volume triangles"),
                lv.volume_triangles as u64,
            ));
            stats.counts.push((
                format!("light {l}: per-triangle baseline triangles"),
                lv.baseline_triangles as u64,
            ));
            stats.counts.push((
                format!("light {l}: depth-pass counting"),
                lv.depth_pass as u64,
            ));
            let full = gpu.width as u64 * gpu.height as u64;
            let area = lv.scissor.map_or(full, |[_, _, w, h]| w as u64 * h as u64);
            stats
                .counts
                .push((format!("light {l}: stencil pixels (scissor)"), area));
        }
        Ok(RenderOutput {
            width: gpu.width,
            height: gpu.height,
            pixels,
            stats,
        })
    }
}

/// Which lighting passes a frame draws: the one pass over the lights that need no stencil,
/// and for each volume light (its index in `Volumes::lights`) its own stencilled pass. A
/// debug view keeps only the light it shows.
pub(super) struct FramePlan {
    plain: Option<LightSet>,
    stencilled: Vec<(usize, LightSet)>,
    output: LightingOutput,
}

impl FramePlan {
    fn new(gpu: &GpuScene, options: &RenderOptions) -> FramePlan {
        let debug_light = gpu.gpu_light.get(options.debug_light).copied();
        let plain = match options.debug {
            None if gpu.plain_lights > 0 => Some(gpu.light_set(0, gpu.plain_lights, false)),
            Some(DebugView::ShadowMask) => debug_light
                .filter(|l| *l < gpu.plain_lights)
                .map(|l| gpu.light_set(l, 1, false)),
            _ => None,
        };
        let stencilled = match options.debug {
            Some(DebugView::Normals) => vec![],
            _ => gpu
                .volumes
                .iter()
                .flat_map(|v| v.lights.iter().enumerate())
                .map(|(i, lv)| (i, gpu.gpu_light[lv.scene_light]))
                .filter(|(_, l)| options.debug.is_none() || Some(*l) == debug_light)
                .map(|(i, l)| (i, gpu.light_set(l, 1, true)))
                .collect(),
        };
        let output = if options.debug == Some(DebugView::ShadowMask) {
            LightingOutput::ShadowMask
        } else {
            LightingOutput::Lit
        };
        FramePlan {
            plain,
            stencilled,
            output,
        }
    }

    fn sets(&self) -> Vec<LightSet> {
        self.plain
            .iter()
            .copied()
            .chain(self.stencilled.iter().map(|(_, s)| *s))
            .collect()
    }
}

/// Passes 2-4 inside one dynamic rendering over the HDR target and the depth-stencil.
fn record_scene(
    cmd: &Cmd,
    scene: &Scene,
    gpu: &GpuScene,
    passes: &Passes,
    plan: &FramePlan,
    options: &RenderOptions,
    timestamps: &mut Timestamps,
) {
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
    // Depth and stencil live only inside this rendering: cleared on load (depth 1, stencil 0)
    // and not stored, except for the stencil view, which copies the counts out afterwards.
    let keep = options.debug == Some(DebugView::Stencil);
    let depth = attachment(
        t.depth.view,
        raw::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        raw::AttachmentLoadOp::CLEAR,
        if keep {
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

    if let Some(set) = &plan.plain {
        passes.lighting.record(cmd, gpu, set, plan.output);
        timestamps.mark(cmd, format!("lighting: {} lights in one pass", set.count));
    }
    let volumes = gpu.volumes.as_ref();
    for (n, (i, set)) in plan.stencilled.iter().enumerate() {
        let (volumes, lv) = (volumes.unwrap(), &volumes.unwrap().lights[*i]);
        if let Some([x, y, w, h]) = lv.scissor {
            cmd.set_scissor(x as i32, y as i32, w, h);
        }
        // The first light's counts start at the rendering's clear.
        passes.shadow_volume.record(cmd, gpu, volumes, lv, n > 0);
        timestamps.mark(cmd, format!("light {}: stencil volumes", lv.scene_light));
        if options.debug != Some(DebugView::Stencil) {
            passes.lighting.record(cmd, gpu, set, plan.output);
            timestamps.mark(
                cmd,
                format!("light {}: lighting where stencil = 0", lv.scene_light),
            );
        }
        if lv.scissor.is_some() {
            cmd.set_viewport(t.hdr.extent());
        }
    }
    cmd.end_rendering();
}

/// The stencil view: the counts left by the debug light's volumes, one byte per pixel.
fn copy_stencil(cmd: &Cmd, gpu: &GpuScene, buffer: &Buffer) {
    let depth = &gpu.targets.depth;
    cmd.barriers(&[ImageBarrier {
        image: depth,
        src_stage: raw::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
            | raw::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
        src_access: raw::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
        dst_stage: raw::PipelineStageFlags2::COPY,
        dst_access: raw::AccessFlags2::TRANSFER_READ,
        old_layout: raw::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        new_layout: raw::ImageLayout::TRANSFER_SRC_OPTIMAL,
    }]);
    cmd.copy_image_to_buffer(depth, raw::ImageAspectFlags::STENCIL, buffer);
}

/// Pass 5: the HDR target (all samples) into exact 8-bit codes, copied to the host.
fn record_encode(cmd: &Cmd, gpu: &GpuScene, passes: &Passes, tonemap: Tonemap, encoding: Encoding) {
    let t = &gpu.targets;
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
}
