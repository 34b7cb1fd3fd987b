//! The seam every backend fills: a validated scene in, an encoded image out, with what the frame measured; and the frame front-end every GPU backend shares
//! ([`FrontEnd`]): the scene's packed data, D3's volume geometry, the refusals and
//! warnings, and per frame the scene as drawn, the packet, the plan and its counts. What a
//! backend adds is only its translation of the plan (`render/` for ash, `wgpu_backend/`).

pub use crate::codes::DebugView;
use crate::codes::{Encoding, Tonemap};
use crate::plan::{
    check_storage_limit, FramePacket, FramePlan, GpuObject, PeelCounts, Request, SceneData,
    StepKind, TargetSize, VolumeGeometry,
};
use crate::scene::{Scene, ShadowTechnique};
use crate::{Error, Result};
use std::borrow::Cow;
use std::time::Instant;

/// What a frame shows besides the scene itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderOptions {
    pub debug: Option<DebugView>,
    /// Scene index of the light the debug views show.
    pub debug_light: usize,
    /// D3 debug: every shadow volume goes to infinity (the classic volume), which the
    /// bounded extrusion (`geometry/volume/extrusion.rs`) must match count for count
    /// (tests/volume_extrusion.rs compares the two).
    pub infinite_extrusion: bool,
}

impl RenderOptions {
    /// What the planner is asked for; `linear`: the linear image is read back.
    pub fn request(&self, linear: bool) -> Request {
        Request {
            debug: self.debug,
            debug_light: self.debug_light,
            infinite_extrusion: self.infinite_extrusion,
            linear,
        }
    }
}

/// What one frame measured: GPU time per step (timestamps), CPU time per stage, counts.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    pub gpu_ms: Vec<(String, f64)>,
    pub cpu_ms: Vec<(String, f64)>,
    pub counts: Vec<(String, u64)>,
    /// The plan every backend shares (packet, volume extraction), in ms: `senka bench`'s
    /// `plan_ms`.
    #[serde(skip)]
    pub plan_ms: f64,
    /// The backend's own CPU time for the frame, in ms: uploading per-frame data, building
    /// what it lacks (pipelines, bind groups), recording and submitting, the plan excluded:
    /// `senka bench`'s `cpu_ms`.
    #[serde(skip)]
    pub backend_cpu_ms: f64,
    /// The kind of each step of the frame's plan, in order: `gpu_ms[i]` is the time of
    /// `steps[i]` when the device took timestamps. Select steps by these, not by name.
    #[serde(skip)]
    pub steps: Vec<StepKind>,
}

impl Stats {
    /// Whether the frame ran a step whose kind `is` holds for.
    pub fn ran(&self, is: impl Fn(StepKind) -> bool) -> bool {
        self.steps.iter().any(|&k| is(k))
    }

    /// The GPU time of the steps whose kind `is` holds for, in ms (`None`: no such step
    /// was timed).
    pub fn step_ms(&self, is: impl Fn(StepKind) -> bool) -> Option<f64> {
        let mut times = self
            .steps
            .iter()
            .zip(&self.gpu_ms)
            .filter(|(&k, _)| is(k))
            .map(|(_, (_, ms))| ms)
            .peekable();
        times.peek()?;
        Some(times.sum())
    }
}

/// The finished image: 8-bit RGB, row-major from the top-left (empty when the frame was
/// not read back).
pub struct RenderOutput {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
    pub stats: Stats,
}

/// The linear image before tone mapping (`--out FILE.pfm` or `.exr`): RGB, row-major from
/// the top-left, each pixel's samples averaged.
pub struct LinearOutput {
    pub width: u32,
    pub height: u32,
    pub color: Vec<[f32; 3]>,
    pub stats: Stats,
}

impl LinearOutput {
    /// A GPU frame's linear image read back from its HDR target, which holds the values
    /// before `[render] exposure` (the encode multiplies by it on the GPU, output.glsl):
    /// each value times 2^exposure here, the one f32 product the reference makes.
    pub fn exposed(out: RenderOutput, mut color: Vec<[f32; 3]>, scene: &Scene) -> LinearOutput {
        let scale = scene.render.exposure_scale();
        if scale != 1.0 {
            color.iter_mut().flatten().for_each(|c| *c *= scale);
        }
        LinearOutput {
            width: out.width,
            height: out.height,
            color,
            stats: out.stats,
        }
    }
}

pub trait Backend {
    fn name(&self) -> &'static str;
    /// Renders `scene` once (upload included) into 8-bit RGB, tone-mapped and encoded as
    /// the scene says, or the debug view `options` asks for.
    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput>;
    /// Renders `scene` once into its linear image, before tone mapping.
    fn render_linear(&mut self, scene: &Scene, options: &RenderOptions) -> Result<LinearOutput> {
        let _ = (scene, options);
        Err(Error::Unsupported(format!(
            "the {} backend writes no linear image",
            self.name()
        )))
    }
}

/// The CPU ray caster (`reference/`) as a backend.
#[derive(Default)]
pub struct ReferenceBackend {
    /// The last frame's discontinuity mask (`reference::mask`), one flag a pixel.
    discontinuity: Vec<bool>,
}

impl ReferenceBackend {
    /// Which pixels of the last rendered frame comparisons leave out (`senka render --mask`).
    pub fn discontinuity(&self) -> &[bool] {
        &self.discontinuity
    }
}

impl Backend for ReferenceBackend {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        let started = Instant::now();
        let environment_only;
        let rendered = match options.debug {
            Some(DebugView::Environment) => {
                environment_only = crate::reference::debug_environment::environment_only(scene);
                &environment_only
            }
            _ => scene,
        };
        let mut frame = crate::reference::render(rendered);
        self.discontinuity = std::mem::take(&mut frame.discontinuity);
        let pixels = match options.debug {
            None => frame.encode(scene.render.tonemap, scene.render.encoding),
            Some(DebugView::Normals) => frame.debug_normals(),
            Some(DebugView::ShadowMask) => frame.debug_shadow_mask(options.debug_light),
            // Linear and clamped, as every debug view.
            Some(DebugView::Environment) => frame.encode(Tonemap::Clamp, Encoding::Linear),
            Some(DebugView::Stencil) => {
                return Err(Error::input(
                    "--debug",
                    None,
                    "stencil shows the GPU's stencil counts: use --backend ash",
                ))
            }
            Some(DebugView::Cascades) => {
                return Err(Error::input(
                    "--debug",
                    None,
                    "cascades shows which shadow map the GPU reads (the reference casts rays): use --backend ash",
                ))
            }
        };
        Ok(RenderOutput {
            width: frame.width,
            height: frame.height,
            pixels,
            stats: reference_stats(started),
        })
    }

    fn render_linear(&mut self, scene: &Scene, _: &RenderOptions) -> Result<LinearOutput> {
        let started = Instant::now();
        let mut frame = crate::reference::render(scene);
        self.discontinuity = std::mem::take(&mut frame.discontinuity);
        Ok(LinearOutput {
            width: frame.width,
            height: frame.height,
            color: frame.color.iter().map(|c| c.to_array()).collect(),
            stats: reference_stats(started),
        })
    }
}

fn reference_stats(started: Instant) -> Stats {
    Stats {
        cpu_ms: vec![(
            "reference render".into(),
            started.elapsed().as_secs_f64() * 1e3,
        )],
        ..Stats::default()
    }
}

/// What the scene format describes but no backend draws yet: textures draw as untextured
/// surfaces, with a warning; so does a mirror material on an object that is no plane
/// (drawn as a plain surface) or that is transparent (drawn as transparent), and a planar
/// light with no receiver (D1 shadows only receivers: it lights everything, unshadowed).
/// `refraction = true` (T1) is the reference backend's alone: the GPU backends warn and
/// draw the refraction-free model. Nothing is refused today; the `Result` stays for what
/// a later format key may need to refuse.
pub fn refuse_or_warn_unbuilt(scene: &Scene) -> Result<()> {
    let planar = scene
        .lights
        .iter()
        .any(|l| l.shadow == ShadowTechnique::Planar);
    if planar && !scene.objects.iter().any(|o| o.receives_planar_shadows) {
        log::warn!(
            "a planar light (D1) with no receiver (receives_planar_shadows = true on a plane) shadows nothing"
        );
    }
    if scene.render.refraction {
        log::warn!(
            "render.refraction = true: refraction (T1) is drawn by the reference backend only; \
             this backend draws the refraction-free model (T2/T3 straight through)"
        );
    }
    let used = || scene.objects.iter().map(|o| scene.material_of(o));
    for (unbuilt, what) in [
        (
            used().any(|m| m.mirror && m.is_transparent()),
            "a transparent mirror material is drawn transparent, reflecting nothing (L1 mirrors are opaque)",
        ),
        (
            scene
                .objects
                .iter()
                .any(|o| {
                    // A transparent one has the warning above (mirror_plane is None for it).
                    let m = scene.material_of(o);
                    m.mirror && !m.is_transparent() && scene.mirror_plane(o).is_none()
                }),
            "a mirror material on an object that is no plane is drawn as a plain surface (L1 mirrors are planar)",
        ),
    ] {
        if unbuilt {
            log::warn!("{what}: not built yet");
        }
    }
    Ok(())
}

/// The scene as a GPU backend draws it under `options`: a multisampled depth-stencil
/// cannot be copied, so the stencil view draws 1 sample.
pub fn as_drawn<'a>(scene: &'a Scene, options: &RenderOptions) -> Cow<'a, Scene> {
    match options.debug == Some(DebugView::Stencil) && scene.render.msaa != 1 {
        true => Cow::Owned(Scene {
            render: crate::scene::RenderSettings {
                msaa: 1,
                ..scene.render.clone()
            },
            ..scene.clone()
        }),
        false => Cow::Borrowed(scene),
    }
}

/// One scene as every GPU backend prepares it: checked (refusals, warnings), its meshes
/// and materials packed, D3's welded casters once a light needs them, and the frame packet
/// each frame refills.
pub struct FrontEnd {
    pub data: SceneData,
    /// Made when a light first casts volumes; the backend uploads its vertices.
    pub volumes: Option<VolumeGeometry>,
    pub packet: FramePacket,
}

/// One frame as the front-end planned it.
pub struct Planned {
    pub plan: FramePlan,
    pub size: TargetSize,
    /// The packet and the plan, D3's extraction included: `Stats::plan_ms`.
    pub plan_ms: f64,
    pub steps: Vec<StepKind>,
    pub counts: Vec<(String, u64)>,
    /// What the plan was made for, to make it again (`FrontEnd::peeled`).
    request: Request,
}

impl FrontEnd {
    /// `--stats`' `environment prefilter` entry (docs/interface.md section 7): the CPU time
    /// the environment's GPU tables took when this frame packed the scene (`new_scene`), 0
    /// when it reused them; none without an environment.
    pub fn prefilter_stat(&self, new_scene: bool) -> Option<(String, f64)> {
        let elapsed = self.data.environment_prefilter?;
        let ms = match new_scene {
            true => elapsed.as_secs_f64() * 1e3,
            false => 0.0,
        };
        Some(("environment prefilter".into(), ms))
    }

    /// `max_storage_bytes`: the most one storage-buffer binding may span on the device.
    pub fn new(scene: &Scene, max_storage_bytes: u64) -> Result<FrontEnd> {
        refuse_or_warn_unbuilt(scene)?;
        let data = SceneData::new(scene);
        let objects = scene.objects.len() * std::mem::size_of::<GpuObject>();
        let mut buffers = data.storage_bytes().to_vec();
        buffers.push(("objects", objects as u64));
        check_storage_limit(&buffers, max_storage_bytes)?;
        Ok(FrontEnd {
            data,
            volumes: None,
            packet: FramePacket::default(),
        })
    }

    /// Whether `scene` can be drawn with this upload (the same meshes and materials).
    pub fn matches(&self, scene: &Scene) -> bool {
        self.data.matches(scene)
    }

    /// The packet and plan of one frame of `scene` (drawn as [`as_drawn`] says) under
    /// `options`, reading back the linear image (`linear`) or the encoded one; `clip` is
    /// the backend's clip-space correction (`FramePacket::build`).
    pub fn plan(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        linear: bool,
        clip: glam::Mat4,
    ) -> Planned {
        let t = Instant::now();
        let scene = as_drawn(scene, options);
        let needs_volumes = scene
            .lights
            .iter()
            .any(|l| l.shadow == ShadowTechnique::Volume);
        if needs_volumes && self.volumes.is_none() {
            self.volumes = Some(VolumeGeometry::new(&self.data));
        }
        let request = options.request(linear);
        let volumes = self.volumes.as_ref().filter(|_| needs_volumes);
        self.packet
            .build(&scene, &self.data, volumes, &request, clip);
        let plan = FramePlan::new(&self.packet, &request);
        let plan_ms = t.elapsed().as_secs_f64() * 1e3;
        Planned {
            size: plan.target_size(&self.packet),
            steps: plan.kinds(&self.packet),
            counts: frame_counts(&scene, &self.packet),
            plan,
            plan_ms,
            request,
        }
    }

    /// T4 `exact`: the frame's plan made again once `view`'s layer-count step has been
    /// read back (`counts`: its rows of one byte a pixel, `row_bytes` apart): it peels as
    /// many layers as the view has. The steps up to that count step are the same as
    /// before (the counts change only what follows it), so a backend goes on recording
    /// after it; the targets and pipelines made for the first plan serve this one.
    pub fn peeled(&mut self, planned: &mut Planned, view: u32, counts: &[u8], row_bytes: usize) {
        let t = Instant::now();
        let output = self.packet.output();
        let cap = self.packet.peel_layers;
        let measured = PeelCounts::measure(counts, row_bytes, output.width, output.height, cap);
        self.packet.set_peel_counts(view, measured);
        let plan = FramePlan::new(&self.packet, &planned.request);
        debug_assert!(planned.size.holds(&plan.target_size(&self.packet)));
        planned.steps = plan.kinds(&self.packet);
        let layers = self.packet.peel_counts(view).map_or(0, |c| c.layers.len());
        let name = match self.packet.views[view as usize].in_mirror {
            false => "transparent layers peeled".to_string(),
            true => format!(
                "transparent layers peeled in mirror {}",
                self.packet.scene_view_ordinal(view) - 1
            ),
        };
        planned.counts.push((name, layers as u64));
        planned.plan = plan;
        planned.plan_ms += t.elapsed().as_secs_f64() * 1e3;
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
        let area = lv.scissor.map_or(full, |[_, _, w, h]| w as u64 * h as u64);
        for (what, n) in [
            ("silhouette edges", lv.silhouette_edges as u64),
            ("volume triangles", lv.volume_triangles as u64),
            (
                "per-triangle baseline triangles",
                lv.baseline_triangles as u64,
            ),
            ("depth-pass counting", lv.depth_pass as u64),
            ("bounded extrusion", lv.far_plane.is_some() as u64),
            ("culled casters", lv.culled_casters as u64),
            ("stencil pixels (scissor)", area),
        ] {
            counts.push((format!("light {}: {what}", lv.scene_light), n));
        }
    }
    counts
}
