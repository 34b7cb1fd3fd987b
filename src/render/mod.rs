//! The ash backend: executes the frame plan of `plan/` on Vulkan. Resources live as long as
//! what they hold (`resources.rs`: the scene's buffers, the targets of one output size, the
//! shadow atlas), per-frame data lives in one of [`FRAMES_IN_FLIGHT`] slots (`frames.rs`),
//! pipelines are built the first time a plan needs them (`pipelines.rs`), and each step of
//! the plan is one pass (`execute.rs`, `passes/`).
//!
//! [`Renderer::render`] draws a scene and waits for its image. A caller that draws many
//! frames of one scene prepares it once ([`Renderer::prepare`]) and submits frames
//! ([`Renderer::submit`]) that do not wait unless read back ([`Renderer::finish`]).

mod clip;
mod execute;
mod frames;
mod layout;
pub mod passes;
mod pipelines;
mod resources;
mod shaders;

pub use crate::plan::{DebugView, RenderOptions};

use crate::lighting::encode::encode_pixel;
use crate::plan::{
    refuse_or_warn_unbuilt, AtlasDesc, FramePacket, FramePlan, SceneData, Step, VolumeGeometry,
};
use crate::scene::{Scene, ShadowTechnique};
use crate::vk::{Context, Image, Semaphore, Swapchain};
use crate::{Error, Result};
use clip::VULKAN_CLIP;
use frames::FrameSlot;
use layout::Layouts;
use pipelines::Pipelines;
use resources::{SceneBuffers, TargetSize, Targets, VolumeBuffers};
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

/// What one frame measured: GPU time per step (timestamps), CPU time per stage, counts.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    pub gpu_ms: Vec<(String, f64)>,
    pub cpu_ms: Vec<(String, f64)>,
    pub counts: Vec<(String, u64)>,
}

/// The finished image: 8-bit RGB, row-major from the top-left (empty when the frame was
/// not read back).
pub struct RenderOutput {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
    pub stats: Stats,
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
    data: SceneData,
    buffers: Arc<SceneBuffers>,
    volume_geometry: Option<VolumeGeometry>,
    volume_buffers: Option<Arc<VolumeBuffers>>,
    targets: Option<Arc<Targets>>,
    atlas: Option<(AtlasDesc, Arc<Image>)>,
    packet: FramePacket,
}

impl PreparedScene {
    /// Whether `scene` can be drawn with this upload (the same meshes and materials).
    pub fn matches(&self, scene: &Scene) -> bool {
        self.data.matches(scene)
    }
}

/// A frame whose fence has not been waited for.
struct InFlight {
    frame: u64,
    width: u32,
    height: u32,
    readback: bool,
    /// The readback holds a B8G8R8A8 swapchain image.
    bgr: bool,
    stencil: bool,
    started: Instant,
    cpu_ms: Vec<(String, f64)>,
    counts: Vec<(String, u64)>,
}

pub struct Renderer {
    // First, so dropping the renderer waits for every frame before anything else goes.
    slots: Vec<FrameSlot>,
    in_flight: Vec<Option<InFlight>>,
    /// Outputs of frames whose slot was reused before `finish` asked for them.
    finished: VecDeque<(u64, RenderOutput)>,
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
            pipelines: Pipelines::new(ctx, &layouts.pipeline)?,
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

    /// Uploads `scene`'s meshes and materials: done once, drawn many times.
    pub fn prepare(&mut self, scene: &Scene) -> Result<PreparedScene> {
        refuse_or_warn_unbuilt(scene)?;
        let data = SceneData::new(scene);
        let buffers = Arc::new(SceneBuffers::new(&self.ctx, &self.layouts, &data)?);
        self.counters.scene_uploads += 1;
        Ok(PreparedScene {
            data,
            buffers,
            volume_geometry: None,
            volume_buffers: None,
            targets: None,
            atlas: None,
            packet: FramePacket::default(),
        })
    }

    /// Draws one frame of `scene` and waits for its image. The upload of the previous call
    /// is reused when the scene has the same meshes and materials (only lights, camera,
    /// transforms or the output size changed).
    pub fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        let t = Instant::now();
        let mut prepared = match self.cached.take() {
            Some(p) if p.matches(scene) => p,
            _ => self.prepare(scene)?,
        };
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;
        let out = self.draw(scene, &mut prepared, options);
        self.cached = Some(prepared);
        let mut out = out?;
        out.stats
            .cpu_ms
            .insert(0, ("scene upload".into(), upload_ms));
        Ok(out)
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
        self.submit_to(prepared, scene, options, readback, None)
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
        let readback = present.screenshot;
        self.submit_to(prepared, scene, options, readback, Some(present))
    }

    fn submit_to(
        &mut self,
        prepared: &mut PreparedScene,
        scene: &Scene,
        options: &RenderOptions,
        readback: bool,
        present: Option<Presentation>,
    ) -> Result<FrameTicket> {
        let started = Instant::now();
        if !prepared.matches(scene) {
            return Err(Error::Unsupported(
                "the scene's meshes or materials changed since it was prepared: prepare it again"
                    .into(),
            ));
        }
        // Multisampled images cannot be copied to a buffer: the stencil view reads 1 sample.
        let single;
        let scene = if options.debug == Some(DebugView::Stencil) && scene.render.msaa != 1 {
            single = Scene {
                render: crate::scene::RenderSettings {
                    msaa: 1,
                    ..scene.render.clone()
                },
                ..scene.clone()
            };
            &single
        } else {
            scene
        };
        let index = (self.next_frame % FRAMES_IN_FLIGHT as u64) as usize;
        self.collect(index)?;
        let waited_ms = started.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let needs_volumes = scene
            .lights
            .iter()
            .any(|l| l.shadow == ShadowTechnique::Volume);
        if needs_volumes && prepared.volume_geometry.is_none() {
            let geometry = VolumeGeometry::new(&prepared.data);
            prepared.volume_buffers = Some(Arc::new(VolumeBuffers::new(&self.ctx, &geometry)?));
            prepared.volume_geometry = Some(geometry);
            self.counters.volume_uploads += 1;
        }
        let volumes = prepared.volume_geometry.as_ref().filter(|_| needs_volumes);
        prepared
            .packet
            .build(scene, &prepared.data, volumes, options, VULKAN_CLIP);
        let packet = &prepared.packet;
        let plan = FramePlan::new(packet, options);
        let plan_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let output = packet.output();
        let size = TargetSize {
            width: output.width,
            height: output.height,
            samples: output.samples,
            stencil: plan.needs_stencil(),
            gbuffer: plan.needs_gbuffer(),
            reflection: plan.needs_reflection(),
            peel: plan.needs_peel_layer(),
        };
        // A G-buffer, reflection or peel target once made stays (a debug view's frame must
        // not rebuild the targets).
        let fits = |t: &Targets| {
            TargetSize {
                gbuffer: size.gbuffer,
                reflection: size.reflection,
                peel: size.peel,
                ..t.size
            } == size
                && (t.size.gbuffer || !size.gbuffer)
                && (t.size.reflection || !size.reflection)
                && (t.size.peel || !size.peel)
        };
        if !prepared.targets.as_deref().is_some_and(fits) {
            prepared.targets = Some(Arc::new(Targets::new(&self.ctx, &self.layouts, size)?));
            self.counters.target_builds += 1;
        }
        if let Some(desc) = packet.atlas {
            if prepared.atlas.as_ref().is_none_or(|(d, _)| *d != desc) {
                let atlas = resources::atlas(&self.ctx, desc)?;
                prepared.atlas = Some((desc, Arc::new(atlas)));
                self.counters.atlas_builds += 1;
            }
        }
        self.pipelines
            .prepare(&self.layouts.pipeline, &plan, packet)?;
        if let Some(p) = &present {
            if (p.swapchain.width, p.swapchain.height) != (output.width, output.height) {
                return Err(Error::Unsupported(format!(
                    "a {}x{} frame cannot be presented on a {}x{} swapchain",
                    output.width, output.height, p.swapchain.width, p.swapchain.height
                )));
            }
            self.pipelines
                .present(&self.layouts.pipeline, p.swapchain.format)?;
        }
        let pipelines_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let slot = &mut self.slots[index];
        let atlas: &Image = match (&packet.atlas, &prepared.atlas) {
            (Some(_), Some((_, a))) => a,
            _ => &self.layouts.no_atlas,
        };
        slot.upload(&self.ctx, &self.layouts, packet, VULKAN_CLIP, atlas)?;
        let pixels = output.width as u64 * output.height as u64;
        let stencil = plan.steps.contains(&Step::ReadStencil);
        if readback {
            slot.readback_buffer(&self.ctx, 4 * pixels, false)?;
        }
        if stencil {
            slot.readback_buffer(&self.ctx, pixels, true)?;
        }
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;

        let t = Instant::now();
        let targets = prepared.targets.clone().expect("targets were made above");
        let bg = encode_pixel(output.background, output.tonemap, output.encoding);
        let resources = execute::FrameResources {
            layout: &self.layouts.pipeline,
            frame_set: &slot.set,
            draw_set: &slot.draw_set,
            strides: slot.strides(),
            pipelines: &self.pipelines,
            scene: &prepared.buffers,
            volumes: prepared.volume_buffers.as_deref(),
            volume_indices: &slot.volume_indices,
            sorted_indices: &slot.sorted_indices,
            targets: &targets,
            atlas,
            // A window's screenshot is copied from the presented image instead.
            readback: slot
                .readback
                .as_ref()
                .filter(|_| readback && present.is_none()),
            stencil_readback: slot.stencil_readback.as_ref().filter(|_| stencil),
            background_code: [bg[0] as u32, bg[1] as u32, bg[2] as u32, 255],
        };
        let timestamps = &mut slot.timestamps;
        let onto = present.as_ref().map(|p| {
            let image = &p.swapchain.images[p.index as usize];
            let pipeline = self.pipelines.present_built(p.swapchain.format);
            let screenshot = slot.readback.as_ref().filter(|_| p.screenshot);
            (image, pipeline, screenshot)
        });
        let sync = present
            .as_ref()
            .map(|p| (p.acquired, &p.swapchain.rendered[p.index as usize]));
        // SAFETY: what the frame records is kept until the slot's fence: the scene buffers,
        // targets, atlas and volume buffers by the `slot.keep` calls just below (before the
        // slot can be waited for again), the slot's own buffers, sets and query pool by the
        // slot, and the pipelines, layouts, samplers and `no_atlas` by the renderer, whose
        // Drop waits for every slot first (and `pipelines.prepare` only adds pipelines); a
        // window's swapchain image and semaphores by the caller (`submit_presenting`).
        unsafe {
            slot.recorder.submit_synced(sync, |cmd| {
                execute::record(cmd, &plan, packet, &resources, timestamps);
                if let Some((image, pipeline, screenshot)) = onto {
                    passes::present::record(cmd, pipeline, &targets.encoded, image, screenshot);
                }
            })?
        };
        let record_ms = t.elapsed().as_secs_f64() * 1e3;
        slot.keep(prepared.buffers.clone());
        slot.keep(targets);
        if let (Some(_), Some((_, a))) = (&packet.atlas, &prepared.atlas) {
            slot.keep(a.clone());
        }
        if let Some(v) = &prepared.volume_buffers {
            slot.keep(v.clone());
        }

        let frame = self.next_frame;
        self.next_frame += 1;
        self.counters.frames += 1;
        self.in_flight[index] = Some(InFlight {
            frame,
            width: output.width,
            height: output.height,
            readback,
            bgr: present
                .as_ref()
                .is_some_and(|p| p.swapchain.format == crate::vk::Format::B8G8R8A8_UNORM),
            stencil,
            started,
            cpu_ms: vec![
                ("wait for the slot".into(), waited_ms),
                ("plan (packet + volume extraction)".into(), plan_ms),
                (
                    "shadow-volume extraction".into(),
                    packet.volume_lights.iter().map(|l| l.extract_ms).sum(),
                ),
                ("pipelines".into(), pipelines_ms),
                ("frame upload".into(), upload_ms),
                ("record + submit".into(), record_ms),
            ],
            counts: frame_counts(scene, packet),
        });
        if let Some(f) = self.in_flight[index].as_mut() {
            for lv in &packet.volume_lights {
                f.cpu_ms.push((
                    format!("light {}: volume extraction", lv.scene_light),
                    lv.extract_ms,
                ));
            }
        }
        Ok(FrameTicket(frame))
    }

    /// Waits for a submitted frame and returns its image (when it was read back) and stats.
    pub fn finish(&mut self, ticket: FrameTicket) -> Result<RenderOutput> {
        if let Some(i) = (0..FRAMES_IN_FLIGHT).find(|&i| {
            self.in_flight[i]
                .as_ref()
                .is_some_and(|f| f.frame == ticket.0)
        }) {
            self.collect(i)?;
        }
        match self.finished.iter().position(|(f, _)| *f == ticket.0) {
            Some(k) => Ok(self.finished.remove(k).expect("found").1),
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
            (_, Some(b)) if f.readback => b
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
            },
        };
        if self.finished.len() == KEPT_OUTPUTS {
            self.finished.pop_front();
        }
        self.finished.push_back((f.frame, output));
        Ok(())
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        for slot in &mut self.slots {
            let _ = slot.wait();
        }
    }
}

/// The counts `--stats` reports for a frame.
fn frame_counts(scene: &Scene, packet: &FramePacket) -> Vec<(String, u64)> {
    let mut counts = vec![
        ("objects".into(), packet.objects.len() as u64),
        ("lights".into(), scene.lights.len() as u64),
    ];
    let output = packet.output();
    let full = output.width as u64 * output.height as u64;
    for lv in &packet.volume_lights {
        let l = lv.scene_light;
        counts.push((
            format!("light {l}: silhouette edges"),
            lv.silhouette_edges as u64,
        ));
        counts.push((
            format!("light {l}: volume triangles"),
            lv.volume_triangles as u64,
        ));
        counts.push((
            format!("light {l}: per-triangle baseline triangles"),
            lv.baseline_triangles as u64,
        ));
        counts.push((
            format!("light {l}: depth-pass counting"),
            lv.depth_pass as u64,
        ));
        let area = lv.scissor.map_or(full, |[_, _, w, h]| w as u64 * h as u64);
        counts.push((format!("light {l}: stencil pixels (scissor)"), area));
    }
    counts
}
