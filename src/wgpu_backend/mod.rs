//! The wgpu backend (feature `wgpu`): translates the same passes of the same [`FramePlan`]
//! (`plan/pass.rs`: attachments, presets, pipeline keys) with the same GLSL as the ash
//! backend (`render/`), on wgpu's Vulkan backend, so the two can be compared on identical
//! work; frame.rs holds its targets, pipelines.rs builds its pipelines from the plan's
//! keys, execute.rs records the passes. It draws every step of the plan:
//! the one-pass frame, shadow maps (map, pcf and pcss), the forward multi-step path (depth +
//! ambient, forward lighting, encode: 4-sample frames), the deferred one (G-buffer,
//! full-screen lighting, the fused encode), D3's shadow volumes (the counts' clear,
//! depth-fail and depth-pass each in one two-sided pipeline, the stencilled lighting steps,
//! `--debug stencil`'s counts), D1's planar shadows and darkening, L1's mirrors (the
//! reflected views' steps where the mirror bit is set, the composite), T1-T4's transparency
//! (sorted objects or triangles, peeled layers) and kd textures. Its pipelines are
//! specialised as the ash backend's, the constants set in the SPIR-V before naga reads it
//! (specialize.rs).
//!
//! Clip space: the plan's views are y up with depth in [0, 1], which is wgpu's own
//! convention, so views are uploaded as they are (the ash backend negates y for Vulkan).
//! The shadow layers' sampling matrices are built with the ash backend's correction all
//! the same: a texture's v runs down the rows in both APIs, and a layer rasterised y up
//! stores the row a Vulkan-style matrix's `0.5 + 0.5 y` names (frame.rs, shadow_map.glsl).
//! The winding that faces a view is the same in both (y flipped in the projection and in
//! the framebuffer for ash, in neither for wgpu).

mod device;
mod execute;
mod frame;
mod frame_data;
mod frame_sets;
mod layouts;
mod pipelines;
mod scene_buffers;
pub mod shaders;
pub mod specialize;
mod timestamps;
pub mod validation;

use crate::backend::{Backend, FrontEnd, LinearOutput, RenderOptions, RenderOutput, Stats};
use crate::config::STENCIL_VOLUME_COUNT_MASK;
use crate::plan::Step;
use crate::scene::Scene;
use crate::{Error, Result};
use frame::{Frame, SceneBuffers};
use layouts::Layouts;
use pipelines::Pipelines;
pub use shaders::ShaderPath;
use std::time::Instant;
use timestamps::Timestamps;

/// The ash backend's clip correction (render/clip.rs), applied to the shadow layers'
/// sampling matrices only (the module comment says why).
const VULKAN_SAMPLING_CLIP: glam::Mat4 = glam::Mat4::from_cols(
    glam::Vec4::new(1.0, 0.0, 0.0, 0.0),
    glam::Vec4::new(0.0, -1.0, 0.0, 0.0),
    glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
    glam::Vec4::new(0.0, 0.0, 0.0, 1.0),
);

/// How a draw finds its object's record and material (`senka bench`'s two wgpu backends,
/// docs/interface.md "Machine-readable output").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DrawData {
    /// `wgpu`: the backend as it renders, every object's record in one storage buffer
    /// indexed by the draw's instance.
    #[default]
    Instanced,
    /// `wgpu-dynamic-offsets`: the way most wgpu code is written, one bind group per draw
    /// at a dynamic uniform offset.
    DynamicOffsets,
}

impl DrawData {
    /// The backend's name in `senka bench --backends`.
    pub fn bench_name(self) -> &'static str {
        match self {
            DrawData::Instanced => "wgpu",
            DrawData::DynamicOffsets => "wgpu-dynamic-offsets",
        }
    }
}

pub struct WgpuRenderer {
    gpu: device::Gpu,
    draw_data: DrawData,
    path: ShaderPath,
    layouts: Layouts,
    pipelines: Pipelines,
    /// The last scene's front-end and upload, reused while its meshes and materials stay
    /// the same.
    cached: Option<Cached>,
    /// The last frame's buffers, targets and bind groups, written again for the next.
    frame: Option<Frame>,
    /// The step timestamps' query set and buffers, when the device takes timestamps.
    timestamps: Option<Timestamps>,
}

/// A scene as this backend keeps it between frames.
struct Cached {
    front: FrontEnd,
    buffers: SceneBuffers,
    /// D3's welded caster vertices (`FrontEnd::volumes`), uploaded when a light first casts
    /// volumes (ash: `VolumeBuffers`).
    volumes: Option<wgpu::Buffer>,
}

impl WgpuRenderer {
    /// On the first Vulkan adapter whose name contains `device` (any when `None`), with the
    /// validation layer when `validation`.
    pub fn new(device: Option<&str>, validation: bool) -> Result<WgpuRenderer> {
        Self::with_draw_data(device, validation, DrawData::default())
    }

    /// As `new`, its draws finding their records as `draw_data` says.
    pub fn with_draw_data(
        device: Option<&str>,
        validation: bool,
        draw_data: DrawData,
    ) -> Result<WgpuRenderer> {
        Self::with_modes(device, validation, draw_data, ShaderPath::Naga)
    }

    /// As `with_draw_data`, its modules handed to wgpu by `path`.
    pub fn with_modes(
        device: Option<&str>,
        validation: bool,
        draw_data: DrawData,
        path: ShaderPath,
    ) -> Result<WgpuRenderer> {
        let gpu = device::open(device, validation, path == ShaderPath::Passthrough)?;
        let layouts = Layouts::new(&gpu.device);
        let modules = match draw_data {
            DrawData::Instanced => &shaders::INSTANCED,
            DrawData::DynamicOffsets => &shaders::DYNAMIC_OFFSETS,
        };
        Ok(WgpuRenderer {
            gpu,
            draw_data,
            path,
            layouts,
            pipelines: Pipelines::new(modules, path),
            cached: None,
            frame: None,
            timestamps: None,
        })
    }

    /// How this renderer's draws find their records.
    pub fn draw_data(&self) -> DrawData {
        self.draw_data
    }

    /// How this renderer hands wgpu its modules.
    pub fn shader_path(&self) -> ShaderPath {
        self.path
    }

    /// The wgpu device, for a test that calls it directly (tests/wgpu_draw_data.rs's
    /// negative control of the validation capture).
    pub fn wgpu_device(&self) -> &wgpu::Device {
        &self.gpu.device
    }

    /// The adapter's name.
    pub fn device_name(&self) -> &str {
        &self.gpu.name
    }

    /// The optional wgpu features the adapter lacks (timestamps: without them a frame's
    /// `Stats::gpu_ms` is empty).
    pub fn missing_features(&self) -> &[&'static str] {
        &self.gpu.missing_optional
    }
}

impl Backend for WgpuRenderer {
    fn name(&self) -> &'static str {
        "wgpu"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        Ok(self.render_frame(scene, options, false)?.0)
    }

    fn render_linear(&mut self, scene: &Scene, options: &RenderOptions) -> Result<LinearOutput> {
        let (out, color) = self.render_frame(scene, options, true)?;
        Ok(LinearOutput::exposed(out, color, scene))
    }
}

impl WgpuRenderer {
    /// One frame of `scene`, its encoded image read back, or (`linear`) its linear one.
    fn render_frame(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        linear: bool,
    ) -> Result<(RenderOutput, Vec<[f32; 3]>)> {
        let started = Instant::now();
        let device = &self.gpu.device;
        let queue = &self.gpu.queue;
        // A new scene's data (the shared CPU work the ash backend does in `prepare`) and
        // its upload (this backend's).
        let (mut scene_data_ms, mut scene_upload_ms) = (0.0, 0.0);
        let mut new_scene = false;
        let mut cached = match self.cached.take() {
            Some(c) if c.front.matches(scene) => c,
            _ => {
                new_scene = true;
                let max_storage = device.limits().max_storage_buffer_binding_size;
                let front = FrontEnd::new(scene, max_storage)?;
                scene_data_ms = started.elapsed().as_secs_f64() * 1e3;
                let t = Instant::now();
                let buffers = SceneBuffers::new(device, queue, &self.layouts, &front.data);
                scene_upload_ms = t.elapsed().as_secs_f64() * 1e3;
                Cached {
                    front,
                    buffers,
                    volumes: None,
                }
            }
        };
        let prefilter = cached.front.prefilter_stat(new_scene);
        let mut planned = cached
            .front
            .plan(scene, options, linear, VULKAN_SAMPLING_CLIP);
        let plan = &planned.plan;
        let cached = self.cached.insert(cached);
        let packet = &cached.front.packet;

        let t = Instant::now();
        if let (Some(geometry), true) = (&cached.front.volumes, cached.volumes.is_none()) {
            cached.volumes = Some(scene_buffers::buffer(
                device,
                "shadow volume vertices",
                bytemuck::cast_slice(&geometry.vertices),
                wgpu::BufferUsages::VERTEX,
            ));
        }
        let reads_stencil = plan.steps.contains(&Step::ReadStencil);
        let frame = match self.frame.take() {
            Some(mut f) => {
                f.update(device, queue, &self.layouts, packet, planned.size);
                self.frame.insert(f)
            }
            None => self.frame.insert(Frame::new(
                device,
                queue,
                &self.layouts,
                packet,
                planned.size,
            )),
        };
        if reads_stencil {
            frame.stencil_readback(device);
        }
        if linear {
            frame.linear_readback(device);
        }
        if plan.next_count(0).is_some() {
            frame.count_readback(device);
        }
        // One mark per step and the start.
        let marks = plan.steps.len() as u32 + 1;
        if self.gpu.timestamps && !self.timestamps.as_ref().is_some_and(|t| t.fits(marks)) {
            self.timestamps = Some(Timestamps::new(device, marks));
        }
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let output = packet.output();
        let works = plan.works(packet);
        self.pipelines
            .prepare(device, &self.layouts, &works, packet, &planned.size);
        let bound = execute::Bound {
            layouts: &self.layouts,
            scene: &cached.buffers,
            frame,
            instanced: self.draw_data == DrawData::Instanced,
            volume_vertices: cached.volumes.as_ref(),
            size: planned.size,
        };
        if let Some(t) = self.timestamps.as_mut() {
            t.clear();
        }
        let mut timestamps = self.timestamps.as_mut();
        let encoder = || {
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            })
        };
        // T4 `exact`: the frame stops after each view's layer-count step until its counts
        // are read, and goes on with the plan made again from them (the same steps up to
        // there: `FrontEnd::peeled`).
        let (mut works, mut from) = (works, 0);
        loop {
            let count = planned.plan.next_count(from);
            let end = count.map_or(planned.plan.steps.len(), |(step, _)| step + 1);
            let mut part = encoder();
            let marks = timestamps.as_deref_mut();
            execute::record(
                &mut part,
                &self.pipelines,
                &bound,
                &planned.plan,
                (&works[..], from..end),
                &cached.front.packet,
                marks,
            )?;
            let Some((_, view)) = count else {
                if let Some(t) = &timestamps {
                    t.resolve(&mut part);
                }
                queue.submit([part.finish()]);
                break;
            };
            queue.submit([part.finish()]);
            let buffer = frame_count_readback(bound.frame)?;
            let row = bound.frame.count_row;
            // The rows as they are copied (padded): `peeled` reads `row` bytes apart.
            let rows = (row, output.height);
            let counts = read_rows(&self.gpu, buffer, row, rows, 1, |p| p[0])?;
            cached
                .front
                .peeled(&mut planned, view, &counts, row as usize);
            works = planned.plan.works(&cached.front.packet);
            from = end;
        }
        let plan_ms = planned.plan_ms;
        let record_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        if let Some(t) = &timestamps {
            t.map();
        }
        let size = (output.width, output.height);
        let read = match (
            frame.stencil_readback.as_ref().filter(|_| reads_stencil),
            frame.linear_readback.as_ref().filter(|_| linear),
        ) {
            (Some(counts), _) => {
                read_stencil(&self.gpu, counts, frame.stencil_row, size).map(|p| (p, vec![]))
            }
            // RGBA, 32-bit floats in the device's (little-endian) order.
            (_, Some(b)) => read_rows(&self.gpu, b, frame.linear_row, size, 16, |p| {
                let channel = |k: usize| f32::from_le_bytes([p[k], p[k + 1], p[k + 2], p[k + 3]]);
                [channel(0), channel(4), channel(8)]
            })
            .map(|color| (vec![], color)),
            _ => read_rows(&self.gpu, &frame.readback, frame.padded_row, size, 4, |p| {
                [p[0], p[1], p[2]]
            })
            .map(|pixels| (pixels, vec![])),
        };
        let gpu_ms = match (&read, &timestamps) {
            (Ok(_), Some(t)) => t
                .read(queue.get_timestamp_period())
                .map_err(|e| Error::Unsupported(format!("wgpu: mapping the step timestamps: {e}"))),
            _ => Ok(vec![]),
        };
        if read.is_err() || gpu_ms.is_err() {
            // A buffer left mapped could not be written by the next frame: start afresh.
            self.frame = None;
            self.timestamps = None;
        }
        let ((pixels, color), gpu_ms) = (read?, gpu_ms?);
        let wait_ms = t.elapsed().as_secs_f64() * 1e3;
        let out = RenderOutput {
            width: output.width,
            height: output.height,
            pixels,
            stats: Stats {
                gpu_ms,
                // The environment's prefiltering, part of the scene data, named apart.
                cpu_ms: [("scene data (a new scene)".into(), scene_data_ms)]
                    .into_iter()
                    .chain(prefilter)
                    .chain([
                        ("scene upload (a new scene)".into(), scene_upload_ms),
                        ("plan (packet + volume extraction)".into(), plan_ms),
                        (
                            "frame upload + what the frame lacks (buffers, targets, bind groups)"
                                .into(),
                            upload_ms,
                        ),
                        (
                            "record (pipelines built on first use) + submit".into(),
                            record_ms,
                        ),
                        ("wait + readback".into(), wait_ms),
                        (
                            "frame (all of it)".into(),
                            started.elapsed().as_secs_f64() * 1e3,
                        ),
                    ])
                    .collect(),
                plan_ms,
                backend_cpu_ms: scene_upload_ms + upload_ms + record_ms,
                steps: planned.steps,
                counts: planned.counts,
            },
        };
        Ok((out, color))
    }
}

/// The layer counts' readback buffer (made before the frame when its plan counts layers).
fn frame_count_readback(frame: &Frame) -> Result<&wgpu::Buffer> {
    frame
        .count_readback
        .as_ref()
        .ok_or_else(|| Error::Unsupported("no layer-count readback buffer".into()))
}

/// Waits for the frame, then gives `pixel` of each `bytes`-byte texel of `buffer`'s
/// rows (`row` bytes apart), row-major from the top-left.
fn read_rows<T>(
    gpu: &device::Gpu,
    buffer: &wgpu::Buffer,
    row: u32,
    (width, height): (u32, u32),
    bytes: usize,
    pixel: impl Fn(&[u8]) -> T,
) -> Result<Vec<T>> {
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| Error::Unsupported(format!("wgpu: waiting for the frame: {e}")))?;
    let mapped = slice
        .get_mapped_range()
        .map_err(|e| Error::Unsupported(format!("wgpu: mapping the readback: {e}")))?;
    let row = row as usize;
    let pixels = (0..height as usize)
        .flat_map(|y| {
            let line = &mapped[y * row..y * row + bytes * width as usize];
            line.chunks_exact(bytes).map(&pixel).collect::<Vec<_>>()
        })
        .collect();
    drop(mapped);
    buffer.unmap();
    Ok(pixels)
}

/// `--debug stencil`: each pixel's count bits as the ash backend shows them (64 a count,
/// render/mod.rs `collect`).
fn read_stencil(
    gpu: &device::Gpu,
    counts: &wgpu::Buffer,
    row: u32,
    size: (u32, u32),
) -> Result<Vec<[u8; 3]>> {
    read_rows(gpu, counts, row, size, 1, |s| {
        [(64 * (s[0] as u32 & STENCIL_VOLUME_COUNT_MASK)).min(255) as u8; 3]
    })
}
