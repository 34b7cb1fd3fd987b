//! Frame orchestration: uploads a scene, builds the passes once per sample count, and
//! records one frame (`frame.rs`) pass after pass (`passes/`).

mod frame;
pub mod gpu;
mod gpu_scene;
pub mod passes;
mod shaders;
mod volumes;

pub use gpu_scene::GpuScene;

use crate::scene::Scene;
use crate::vk::{
    raw, Context, DescriptorSetLayout, PipelineLayout, Recorder, Sampler, SamplerDesc, Timestamps,
};
use crate::Result;
use passes::{
    depth_ambient::DepthAmbientPass, encode::EncodePass, lighting::LightingPass,
    shadow_map::ShadowMapPass, shadow_volume::ShadowVolumePass,
};
use std::collections::HashMap;

/// Diagnostic images instead of the lit image (INTERFACE.md `--debug`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DebugView {
    /// min(64 * count, 255) grey: the shadow-volume stencil count of one light.
    Stencil,
    /// round(255 * (n * 0.5 + 0.5)).
    Normals,
    /// 255 lit, 0 shadowed, PCF values between, for one light.
    ShadowMask,
}

#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    pub debug: Option<DebugView>,
    /// Scene index of the light the debug views show.
    pub debug_light: usize,
}

/// What one frame measured: GPU time per pass (timestamps), CPU time per step, counts.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    pub gpu_ms: Vec<(String, f64)>,
    pub cpu_ms: Vec<(String, f64)>,
    pub counts: Vec<(String, u64)>,
}

/// The finished image: 8-bit RGB, row-major from the top-left.
pub struct RenderOutput {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
    pub stats: Stats,
}

/// What the scene format describes but this renderer does not draw yet: planar shadows are
/// refused (a light without its shadows would be a wrong image); transparency, mirrors and
/// textures draw as opaque, unmirrored, untextured surfaces, with a warning.
fn refuse_or_warn_unbuilt(scene: &Scene) -> Result<()> {
    if scene
        .lights
        .iter()
        .any(|l| l.shadow == crate::scene::ShadowTechnique::Planar)
    {
        return Err(crate::Error::Unsupported(
            "planar shadows (D1) are not built yet: use map, pcf or volume".into(),
        ));
    }
    let used = || scene.objects.iter().map(|o| scene.material_of(o));
    for (unbuilt, what) in [
        (
            used().any(|m| m.transmission > 0.0),
            "transparent materials (T2/T3) are drawn opaque",
        ),
        (
            used().any(|m| m.mirror),
            "mirrors (L1) are drawn as plain surfaces",
        ),
        (
            used().any(|m| m.kd_texture.is_some()),
            "map_Kd textures are ignored (kd alone)",
        ),
    ] {
        if unbuilt {
            log::warn!("{what}: not built yet");
        }
    }
    Ok(())
}

/// The passes of one sample count.
pub(crate) struct Passes {
    pub depth_ambient: DepthAmbientPass,
    pub lighting: LightingPass,
    pub shadow_volume: ShadowVolumePass,
    pub encode: EncodePass,
}

/// The ash backend: owns the pipelines and the per-frame command recorder.
pub struct Renderer {
    ctx: Context,
    set_layout: DescriptorSetLayout,
    pipeline_layout: PipelineLayout,
    samplers: [Sampler; 2],
    shadow_map: ShadowMapPass,
    passes: HashMap<u32, Passes>,
    recorder: Recorder,
    timestamps: Timestamps,
}

impl Renderer {
    pub fn new(ctx: &Context) -> Result<Renderer> {
        let set_layout =
            DescriptorSetLayout::new(ctx, &gpu_scene::SCENE_BINDINGS, "scene set layout")?;
        let pipeline_layout = PipelineLayout::new(ctx, &[&set_layout], "scene pipeline layout")?;
        let samplers = [
            Sampler::new(
                ctx,
                SamplerDesc::shadow_compare(raw::Filter::NEAREST),
                "shadow compare nearest",
            )?,
            Sampler::new(
                ctx,
                SamplerDesc::shadow_compare(raw::Filter::LINEAR),
                "shadow compare linear",
            )?,
        ];
        Ok(Renderer {
            shadow_map: ShadowMapPass::new(ctx, &pipeline_layout)?,
            ctx: ctx.clone(),
            set_layout,
            pipeline_layout,
            samplers,
            passes: HashMap::new(),
            recorder: Recorder::new(ctx, "frame")?,
            timestamps: Timestamps::new(ctx, 256)?,
        })
    }

    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// Uploads `scene` (meshes, materials, lights, targets): done once, drawn many times.
    pub fn prepare(&mut self, scene: &Scene) -> Result<GpuScene> {
        let samples = scene.render.msaa;
        if !self.passes.contains_key(&samples) {
            let (ctx, layout) = (&self.ctx, &self.pipeline_layout);
            let passes = Passes {
                depth_ambient: DepthAmbientPass::new(ctx, layout, samples)?,
                lighting: LightingPass::new(samples),
                shadow_volume: ShadowVolumePass::new(ctx, layout, samples)?,
                encode: EncodePass::new(ctx, layout, samples)?,
            };
            self.passes.insert(samples, passes);
        }
        refuse_or_warn_unbuilt(scene)?;
        let mut gpu = GpuScene::new(&self.ctx, &self.set_layout, &self.samplers, scene)?;
        gpu.volumes = volumes::Volumes::new(&self.ctx, scene, &gpu)?;
        if let Some(v) = gpu.volumes.as_mut() {
            v.update(scene); // so the plan below sees the volume lights
        }
        self.plan_lighting(&gpu, &RenderOptions::default())?;
        Ok(gpu)
    }

    /// Uploads and draws one frame.
    pub fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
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
        let t = std::time::Instant::now();
        let mut gpu = self.prepare(scene)?;
        let upload_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut out = self.draw(scene, &mut gpu, options)?;
        out.stats.cpu_ms.insert(0, ("upload".into(), upload_ms));
        Ok(out)
    }
}
