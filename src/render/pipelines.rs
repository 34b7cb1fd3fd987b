//! Every pipeline a frame plan can ask for, built the first time a plan needs it and kept
//! for the renderer's life. Every fragment shader is specialised to what the frame outputs
//! (shaders-glsl/include/output.glsl: debug view, tone map, encoding); the shaders that
//! evaluate lights also per variant (variant.glsl): the BRDFs and shading models of the
//! surfaces they draw and what their lights need, so no pixel pays for a model it does not
//! use (llvmpipe runs every branch).

use super::shaders;
use crate::config::{
    PIPELINE_BUILD_THREADS, SHADOW_MAP_DEPTH_BIAS_CONSTANT, SHADOW_MAP_DEPTH_BIAS_SLOPE,
};
use crate::plan::{FramePacket, FramePlan, Step};
pub use crate::plan::{OutputVariant, Variant};
use crate::scene::Transparency;
use crate::vk::{
    formats, Blend, ColorTarget, Context, Format, Pipeline, PipelineDesc, PipelineLayout,
};
use crate::Result;
use std::collections::HashMap;

mod fixed;
mod lit;
pub use fixed::{Fixed, MirrorFixed, PeelFixed};
pub use lit::lit_pipelines;
use lit::{build_lit, where_drawn};

/// The shaders that evaluate lights, by how they find their surfaces and where they write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LitPass {
    /// forward_encoded.frag: the whole frame in one pass (1 sample).
    ForwardEncoded,
    /// forward_lighting.frag: the scene again, depth EQUAL, additive; `in_mirror`: where
    /// the mirror bit is set (a reflected view's step).
    Forward {
        samples: u32,
        stencilled: bool,
        in_mirror: bool,
    },
    /// deferred_lighting.frag: full-screen over the G-buffer, additive.
    Deferred { stencilled: bool, in_mirror: bool },
    /// deferred_encode.frag: full-screen over the G-buffer, then encode.
    DeferredEncode,
    /// transparent.frag: T2 or T3 blended over the HDR target, far to near; `peeled`: one
    /// depth-peeling layer (depth EQUAL to the layer's depth), else depth LESS against the
    /// opaque scene.
    Transparent {
        samples: u32,
        in_mirror: bool,
        equation: Transparency,
        peeled: bool,
    },
}

pub struct Pipelines {
    ctx: Context,
    pub shadow_depth: Pipeline,
    fixed: HashMap<(u32, OutputVariant), Fixed>,
    mirror: HashMap<(u32, OutputVariant), MirrorFixed>,
    /// T4 `exact`, by whether the view is a mirror's.
    peel: HashMap<(bool, OutputVariant), PeelFixed>,
    /// A window's present pass, by swapchain format.
    present: HashMap<Format, Pipeline>,
    /// D1's flattened casters without the clip or the lift (`planar_clip`, `planar_lift`),
    /// by sample count, clip and lift.
    planar_without: HashMap<(u32, bool, bool), Pipeline>,
    lit: HashMap<(LitPass, Variant), Pipeline>,
}

impl Pipelines {
    pub fn new(ctx: &Context, layout: &PipelineLayout) -> Result<Pipelines> {
        let desc =
            PipelineDesc::shadow_depth(SHADOW_MAP_DEPTH_BIAS_CONSTANT, SHADOW_MAP_DEPTH_BIAS_SLOPE)
                .shaders(shaders::SHADOW_DEPTH_VERT, None)
                .targets(&[], Some(formats::SHADOW_DEPTH), 1);
        Ok(Pipelines {
            ctx: ctx.clone(),
            shadow_depth: Pipeline::new(ctx, layout, &desc)?,
            fixed: HashMap::new(),
            mirror: HashMap::new(),
            peel: HashMap::new(),
            present: HashMap::new(),
            planar_without: HashMap::new(),
            lit: HashMap::new(),
        })
    }

    pub fn fixed(&self, samples: u32, output: OutputVariant) -> &Fixed {
        &self.fixed[&(samples, output)]
    }

    /// The mirror pipelines, built when a plan draws a reflection.
    pub fn mirror(&self, samples: u32, output: OutputVariant) -> Option<&MirrorFixed> {
        self.mirror.get(&(samples, output))
    }

    /// The present pass onto a swapchain image of `format`, built on first use.
    pub fn present(&mut self, layout: &PipelineLayout, format: Format) -> Result<&Pipeline> {
        if !self.present.contains_key(&format) {
            let desc = PipelineDesc::fullscreen()
                .named("present")
                .shaders(shaders::FULLSCREEN_VERT, Some(shaders::PRESENT_FRAG))
                .targets(&[ColorTarget::written(format, Blend::None)], None, 1);
            let p = Pipeline::new(&self.ctx, layout, &desc)?;
            self.present.insert(format, p);
        }
        Ok(&self.present[&format])
    }

    /// The present pipeline of `format`, once [`Pipelines::present`] built it.
    pub fn present_built(&self, format: Format) -> &Pipeline {
        &self.present[&format]
    }

    /// The depth-peeling pipelines, built when a plan peels (`in_mirror`: a reflected view's).
    pub fn peel(&self, in_mirror: bool, output: OutputVariant) -> &PeelFixed {
        &self.peel[&(in_mirror, output)]
    }

    /// D1's flattened casters as the packet draws them (`planar_clip`, `planar_lift`).
    pub fn planar_shadow(&self, packet: &FramePacket, output: OutputVariant) -> &Pipeline {
        let samples = packet.output().samples;
        match (packet.planar_clip, packet.planar_lift) {
            (true, true) => &self.fixed(samples, output).planar_shadow,
            (clip, lift) => &self.planar_without[&(samples, clip, lift)],
        }
    }

    pub fn lit(&self, pass: LitPass, variant: Variant) -> &Pipeline {
        &self.lit[&(pass, variant)]
    }

    /// Builds what `plan` draws with (a no-op once every pipeline exists).
    pub fn prepare(
        &mut self,
        layout: &PipelineLayout,
        plan: &FramePlan,
        packet: &FramePacket,
    ) -> Result<()> {
        let samples = packet.output().samples;
        let output = OutputVariant::of(&packet.output());
        if !self.fixed.contains_key(&(samples, output)) {
            let fixed = Fixed::new(&self.ctx, layout, samples, output)?;
            self.fixed.insert((samples, output), fixed);
        }
        let (clip, lift) = (packet.planar_clip, packet.planar_lift);
        let planar = plan
            .steps
            .iter()
            .any(|s| matches!(s, Step::StencilPlanar { .. }));
        let key = (samples, clip, lift);
        if planar && !(clip && lift) && !self.planar_without.contains_key(&key) {
            let p = fixed::planar_shadow(&self.ctx, layout, samples, output, clip, lift)?;
            self.planar_without.insert(key, p);
        }
        if plan.needs_reflection() && !self.mirror.contains_key(&(samples, output)) {
            let mirror = MirrorFixed::new(&self.ctx, layout, samples, output)?;
            self.mirror.insert((samples, output), mirror);
        }
        for step in &plan.steps {
            if let Step::Transparency {
                view,
                peel_layers: 1..,
                ..
            } = step
            {
                let in_mirror = packet.views[*view as usize].in_mirror;
                if !self.peel.contains_key(&(in_mirror, output)) {
                    let peel = PeelFixed::new(&self.ctx, layout, output, in_mirror)?;
                    self.peel.insert((in_mirror, output), peel);
                }
            }
        }
        let mut missing = vec![];
        for key in lit_pipelines(plan, packet) {
            if !self.lit.contains_key(&key) && !missing.contains(&key) {
                missing.push(key);
            }
        }
        for (key, pipeline) in build_lit_in_parallel(&self.ctx, layout, missing)? {
            self.lit.insert(key, pipeline);
        }
        Ok(())
    }
}

/// Builds the lit pipelines `keys` on up to PIPELINE_BUILD_THREADS threads at once: each
/// takes the driver a long time (lavapipe: 50-90 ms, translating and optimising a large
/// shader), all of it on the calling thread, and a frame often needs several.
fn build_lit_in_parallel(
    ctx: &Context,
    layout: &PipelineLayout,
    keys: Vec<(LitPass, Variant)>,
) -> Result<Vec<((LitPass, Variant), Pipeline)>> {
    // Asked only when there is work to share: it reads the cgroup's limits (0.1 ms).
    let threads = match keys.len() {
        0 | 1 => 1,
        _ => std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(PIPELINE_BUILD_THREADS),
    };
    if threads <= 1 {
        return keys
            .into_iter()
            .map(|(pass, variant)| Ok(((pass, variant), build_lit(ctx, layout, pass, variant)?)))
            .collect();
    }
    // Thread t builds keys t, t + threads, ...: an even share whatever the order.
    let results: Vec<Result<Vec<_>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let mine: Vec<_> = keys.iter().copied().skip(t).step_by(threads).collect();
                scope.spawn(move || {
                    mine.into_iter()
                        .map(|(pass, variant)| {
                            Ok(((pass, variant), build_lit(ctx, layout, pass, variant)?))
                        })
                        .collect::<Result<Vec<_>>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    let mut built = vec![];
    for r in results {
        built.extend(r?);
    }
    Ok(built)
}
