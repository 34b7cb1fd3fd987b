//! The ash backend: executes the frame plan of `plan/` on Vulkan. Resources live as long as
//! what they hold (`resources.rs`: the scene's buffers, the targets of one output size, the
//! shadow atlas), per-frame data lives in one of [`FRAMES_IN_FLIGHT`] slots (`frames.rs`),
//! pipelines are built from the plan's keys the first time a plan needs them
//! (`pipelines.rs`), and each pass of the plan is translated into a dynamic rendering
//! (`execute.rs`).
//!
//! [`Renderer::render`] draws a scene and waits for its image. A caller that draws many
//! frames of one scene prepares it once ([`Renderer::prepare`]) and submits frames
//! ([`Renderer::submit`]) that do not wait unless read back ([`Renderer::finish`]).

mod clip;
mod execute;
mod frames;
mod layout;
mod pipelines;
mod present;
mod resources;
mod shaders;
mod submit;

pub use crate::backend::{DebugView, LinearOutput, RenderOptions, RenderOutput, Stats};

use crate::backend::{Backend, FrontEnd};
use crate::plan::{AtlasDesc, StepKind};
use crate::scene::Scene;
use crate::vk::{Context, Image, Semaphore, Swapchain};
use crate::{Error, Result};
use clip::VULKAN_CLIP;
use frames::FrameSlot;
use layout::Layouts;
use pipelines::Pipelines;
use resources::{SceneBuffers, Targets, VolumeBuffers};
use std::collections::VecDeque;
use std::sync::Arc;
use std::time::Instant;

/// Where a frame is presented: swapchain image `index`, acquired with `acquired`
/// signalled when it may be drawn.
pub struct Presentation<'a> {
    pub swapchain: &'a Swapchain,
    pub index: u32,
    pub acquired: &'a Semaphore,
    /// The presented image is read back too (`RenderOutput::pixels`).
    pub screenshot: bool,
}

/// Frames the CPU may record ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// What a frame copies to the host.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Read {
    Nothing,
    /// The encoded image (or a window's presented one).
    Encoded,
    /// The linear image, before tone mapping.
    Linear,
}

impl Read {
    fn encoded(readback: bool) -> Read {
        match readback {
            true => Read::Encoded,
            false => Read::Nothing,
        }
    }
}

/// A submitted frame, to [`Renderer::finish`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[must_use]
pub struct FrameTicket(u64);

/// What the renderer has created since it was made: a test of resource lifetimes reads them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    pub frames: u64,
    /// Scenes whose meshes and materials were uploaded.
    pub scene_uploads: u64,
    /// Volume vertex buffers uploaded (once per scene, when a light first uses volumes).
    pub volume_uploads: u64,
    /// Target sets (HDR, depth-stencil, G-buffer, encoded) created.
    pub target_builds: u64,
    pub atlas_builds: u64,
}

/// A scene uploaded for drawing: its meshes and materials, and what its frames reuse.
pub struct PreparedScene {
    front: FrontEnd,
    buffers: Arc<SceneBuffers>,
    volume_buffers: Option<Arc<VolumeBuffers>>,
    targets: Option<Arc<Targets>>,
    atlas: Option<(AtlasDesc, Arc<Image>)>,
}

impl PreparedScene {
    /// Whether `scene` can be drawn with this upload (the same meshes and materials).
    pub fn matches(&self, scene: &Scene) -> bool {
        self.front.matches(scene)
    }
}

/// A frame whose fence has not been waited for.
struct InFlight {
    frame: u64,
    width: u32,
    height: u32,
    read: Read,
    /// The readback holds a B8G8R8A8 swapchain image.
    bgr: bool,
    stencil: bool,
    steps: Vec<StepKind>,
    started: Instant,
    cpu_ms: Vec<(String, f64)>,
    counts: Vec<(String, u64)>,
    /// `Stats::plan_ms` and `Stats::backend_cpu_ms`.
    plan_ms: f64,
    backend_cpu_ms: f64,
}

pub struct Renderer {
    // First, so dropping the renderer waits for every frame before anything else goes.
    slots: Vec<FrameSlot>,
    in_flight: Vec<Option<InFlight>>,
    /// Outputs of frames whose slot was reused before `finish` asked for them (with the
    /// linear image of a frame that read it).
    finished: VecDeque<(u64, RenderOutput, Vec<[f32; 3]>)>,
    pipelines: Pipelines,
    layouts: Layouts,
    ctx: Context,
    next_frame: u64,
    /// `render`'s upload, reused while the scene's meshes and materials stay the same.
    cached: Option<PreparedScene>,
    counters: Counters,
}

/// How many finished outputs are kept for `finish` after their slot was reused.
const KEPT_OUTPUTS: usize = 16;

impl Renderer {
    pub fn new(ctx: &Context) -> Result<Renderer> {
        let layouts = Layouts::new(ctx)?;
        let slots = (0..FRAMES_IN_FLIGHT)
            .map(|i| FrameSlot::new(ctx, &layouts, i))
            .collect::<Result<_>>()?;
        Ok(Renderer {
            slots,
            in_flight: (0..FRAMES_IN_FLIGHT).map(|_| None).collect(),
            finished: VecDeque::new(),
            pipelines: Pipelines::new(ctx),
            layouts,
            ctx: ctx.clone(),
            next_frame: 0,
            cached: None,
            counters: Counters::default(),
        })
    }

    pub fn context(&self) -> &Context {
        &self.ctx
    }

    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// Each image of the last rendered scene's targets and shadow atlas, with the use the
    /// last successful submission left it in (tests/failed_submission.rs reads them).
    #[cfg(feature = "fault-injection")]
    pub fn tracked_uses(&self) -> Vec<(&'static str, crate::vk::ImageUse)> {
        let Some(p) = &self.cached else {
            return vec![];
        };
        let mut images: Vec<(&'static str, &Image)> = vec![];
        if let Some(t) = &p.targets {
            images.extend([
                ("hdr", &t.hdr),
                ("depth", &t.depth),
                ("encoded", &t.encoded),
            ]);
            if let Some(g) = &t.gbuffer {
                images.extend([("G-buffer a", &g.a), ("G-buffer b", &g.b)]);
            }
            images.extend(t.reflection.iter().map(|r| ("reflection", r)));
            images.extend(t.peel.iter().map(|p| ("peel", p)));
        }
        if let Some((_, a)) = &p.atlas {
            images.push(("atlas", a));
        }
        images
            .into_iter()
            .map(|(name, i)| (name, i.current_use()))
            .collect()
    }

    /// Uploads `scene`'s meshes and materials: done once, drawn many times.
    pub fn prepare(&mut self, scene: &Scene) -> Result<PreparedScene> {
        let front = FrontEnd::new(scene, self.ctx.max_storage_buffer_bytes())?;
        let buffers = Arc::new(SceneBuffers::new(&self.ctx, &self.layouts, &front.data)?);
        self.counters.scene_uploads += 1;
        Ok(PreparedScene {
            front,
            buffers,
            volume_buffers: None,
            targets: None,
            atlas: None,
        })
    }

    /// Draws one frame of `scene` and waits for its image. The upload of the previous call
    /// is reused when the scene has the same meshes and materials (only lights, camera,
    /// transforms or the output size changed).
    pub fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        Ok(self.render_reading(scene, options, Read::Encoded)?.0)
    }

    /// [`Renderer::render`] into the linear image, before tone mapping (`--out FILE.pfm`).
    pub fn render_linear(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<LinearOutput> {
        let (out, color) = self.render_reading(scene, options, Read::Linear)?;
        Ok(LinearOutput::exposed(out, color, scene))
    }

    fn render_reading(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        read: Read,
    ) -> Result<(RenderOutput, Vec<[f32; 3]>)> {
        let t = Instant::now();
        let (mut prepared, new_scene) = match self.cached.take() {
            Some(p) if p.matches(scene) => (p, false),
            _ => (self.prepare(scene)?, true),
        };
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;
        let prefilter = prepared.front.prefilter_stat(new_scene);
        let out = self
            .submit_to(&mut prepared, scene, options, read, None)
            .and_then(|ticket| self.finish_with_linear(ticket));
        self.cached = Some(prepared);
        let (mut out, linear) = out?;
        out.stats
            .cpu_ms
            .insert(0, ("scene upload".into(), upload_ms));
        // Part of the scene upload, named apart.
        if let Some(entry) = prefilter {
            out.stats.cpu_ms.insert(1, entry);
        }
        Ok((out, linear))
    }

    /// Submits one frame of a prepared scene and waits for its image.
    pub fn draw(
        &mut self,
        scene: &Scene,
        prepared: &mut PreparedScene,
        options: &RenderOptions,
    ) -> Result<RenderOutput> {
        let ticket = self.submit(prepared, scene, options, true)?;
        self.finish(ticket)
    }

    /// Records and submits one frame. It waits only for the frame that last used its slot
    /// ([`FRAMES_IN_FLIGHT`] frames ago); `readback`: its image is copied for `finish`.
    pub fn submit(
        &mut self,
        prepared: &mut PreparedScene,
        scene: &Scene,
        options: &RenderOptions,
        readback: bool,
    ) -> Result<FrameTicket> {
        self.submit_to(prepared, scene, options, Read::encoded(readback), None)
    }

    /// The frame slot the next submit takes.
    pub fn next_slot(&self) -> usize {
        (self.next_frame % FRAMES_IN_FLIGHT as u64) as usize
    }

    /// Waits for the frame that last used the slot the next submit takes: after this, the
    /// semaphore a window acquires its next image with is free again.
    pub fn wait_for_next_slot(&mut self) -> Result<()> {
        self.collect(self.next_slot())
    }

    /// [`Renderer::submit`] into a window: the frame's encoded image is drawn onto the
    /// acquired swapchain image, which is left ready to present (its `rendered` semaphore
    /// signalled); with `present.screenshot` the presented image is read back for
    /// `finish`. The caller presents it, and keeps the swapchain alive until the frame is
    /// done (`wait_idle` before dropping it).
    pub fn submit_presenting(
        &mut self,
        prepared: &mut PreparedScene,
        scene: &Scene,
        options: &RenderOptions,
        present: Presentation,
    ) -> Result<FrameTicket> {
        let read = Read::encoded(present.screenshot);
        self.submit_to(prepared, scene, options, read, Some(present))
    }

    /// Waits for a submitted frame and returns its image (when it was read back) and stats.
    pub fn finish(&mut self, ticket: FrameTicket) -> Result<RenderOutput> {
        Ok(self.finish_with_linear(ticket)?.0)
    }

    /// [`Renderer::finish`], with the linear image of a frame that read it.
    fn finish_with_linear(&mut self, ticket: FrameTicket) -> Result<(RenderOutput, Vec<[f32; 3]>)> {
        if let Some(i) = (0..FRAMES_IN_FLIGHT).find(|&i| {
            self.in_flight[i]
                .as_ref()
                .is_some_and(|f| f.frame == ticket.0)
        }) {
            self.collect(i)?;
        }
        let kept = self.finished.iter().position(|(f, _, _)| *f == ticket.0);
        match kept.and_then(|k| self.finished.remove(k)) {
            Some((_, out, linear)) => Ok((out, linear)),
            None => Err(Error::Unsupported(format!(
                "frame {} finished long ago: its output was not kept",
                ticket.0
            ))),
        }
    }

    /// Waits for every submitted frame.
    pub fn wait_idle(&mut self) -> Result<()> {
        (0..FRAMES_IN_FLIGHT).try_for_each(|i| self.collect(i))
    }

    /// Waits for slot `index`'s frame, if one is in flight, and keeps its output.
    fn collect(&mut self, index: usize) -> Result<()> {
        let slot = &mut self.slots[index];
        slot.wait()?;
        let Some(f) = self.in_flight[index].take() else {
            return Ok(());
        };
        let mut cpu_ms = f.cpu_ms;
        cpu_ms.push((
            "frame (extract + record + submit + wait)".into(),
            f.started.elapsed().as_secs_f64() * 1e3,
        ));
        let pixels = match (&slot.stencil_readback, &slot.readback) {
            (Some(b), _) if f.stencil => b
                .mapped()
                .iter()
                .map(|s| {
                    [(64 * (*s as u32 & crate::config::STENCIL_VOLUME_COUNT_MASK)).min(255) as u8;
                        3]
                })
                .collect(),
            (_, Some(b)) if f.read == Read::Encoded => b
                .mapped()
                .chunks_exact(4)
                .take((f.width * f.height) as usize)
                .map(|p| match f.bgr {
                    true => [p[2], p[1], p[0]],
                    false => [p[0], p[1], p[2]],
                })
                .collect(),
            _ => vec![],
        };
        // RGBA, 32-bit floats in the device's (little-endian) order.
        let linear = match &slot.readback {
            Some(b) if f.read == Read::Linear => b
                .mapped()
                .chunks_exact(16)
                .take((f.width * f.height) as usize)
                .map(|p| {
                    let channel =
                        |k: usize| f32::from_le_bytes([p[k], p[k + 1], p[k + 2], p[k + 3]]);
                    [channel(0), channel(4), channel(8)]
                })
                .collect(),
            _ => vec![],
        };
        let gpu_ms = slot
            .timestamps
            .read()?
            .into_iter()
            .map(|(l, ns)| (l, ns * 1e-6))
            .collect();
        let output = RenderOutput {
            width: f.width,
            height: f.height,
            pixels,
            stats: Stats {
                gpu_ms,
                cpu_ms,
                counts: f.counts,
                plan_ms: f.plan_ms,
                backend_cpu_ms: f.backend_cpu_ms,
                steps: f.steps,
            },
        };
        if self.finished.len() == KEPT_OUTPUTS {
            self.finished.pop_front();
        }
        self.finished.push_back((f.frame, output, linear));
        Ok(())
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        for slot in &mut self.slots {
            let _ = slot.wait();
        }
        // What this renderer built is kept for the next process while the device lives on.
        self.ctx.save_pipeline_cache();
    }
}

impl Backend for Renderer {
    fn name(&self) -> &'static str {
        "ash"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        Renderer::render(self, scene, options)
    }

    fn render_linear(&mut self, scene: &Scene, options: &RenderOptions) -> Result<LinearOutput> {
        Renderer::render_linear(self, scene, options)
    }
}
