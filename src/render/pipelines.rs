//! Every pipeline a frame plan asks for, by the plan's own key (`plan::PipelineKey`), built
//! the first time a plan needs it and kept for the renderer's life: its fixed-function state
//! is its preset's (`plan/preset.rs`), its shaders its program's, specialised to what the
//! frame outputs (shaders-glsl/include/output.glsl) and, for the programs that evaluate
//! lights, to the variant of what they draw (variant.glsl), so no pixel pays for a model it
//! does not use (llvmpipe runs every branch).

use super::shaders;
use crate::codes::Shading;
use crate::config::PIPELINE_BUILD_THREADS;
use crate::plan::{
    Compare, FixedFunction, FramePacket, PassKeys, PipelineKey, Program, Specialization,
    TargetSize, Work,
};
use crate::vk::{
    formats, Blend, ColorTarget, Context, Format, Pipeline, PipelineDesc, PipelineLayout,
};
use crate::{Error, Result};
use std::collections::HashMap;

pub struct Pipelines {
    ctx: Context,
    built: HashMap<PipelineKey, Pipeline>,
    /// A window's present pass, by swapchain format.
    present: HashMap<Format, Pipeline>,
}

impl Pipelines {
    pub fn new(ctx: &Context) -> Pipelines {
        Pipelines {
            ctx: ctx.clone(),
            built: HashMap::new(),
            present: HashMap::new(),
        }
    }

    /// The pipeline of `key`, which [`Pipelines::prepare`] built from the same plan.
    pub fn get(&self, key: &PipelineKey) -> Result<&Pipeline> {
        self.built
            .get(key)
            .ok_or_else(|| Error::Unsupported(format!("no pipeline was built for {key:?}")))
    }

    /// Builds every pipeline `works` draw with that is not built yet (a no-op once every
    /// one exists): the keys are the plan's, as the recording looks them up.
    pub fn prepare(
        &mut self,
        layout: &PipelineLayout,
        works: &[Vec<Work>],
        packet: &FramePacket,
        size: &TargetSize,
    ) -> Result<()> {
        let mut missing = vec![];
        for pass in works.iter().flatten().filter_map(|w| match w {
            Work::Render(p) => Some(p),
            Work::Copy { .. } => None,
        }) {
            let keys = PassKeys::of(pass, packet, size);
            for call in &pass.draws {
                for key in keys.keys(call, packet) {
                    if !self.built.contains_key(&key) && !missing.contains(&key) {
                        missing.push(key);
                    }
                }
            }
        }
        for (key, pipeline) in build_in_parallel(&self.ctx, layout, missing)? {
            self.built.insert(key, pipeline);
        }
        Ok(())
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
    pub fn present_built(&self, format: Format) -> Option<&Pipeline> {
        self.present.get(&format)
    }
}

/// The Vulkan format of a plan's format.
pub fn format_of(ctx: &Context, f: crate::plan::Format) -> Format {
    use crate::plan::Format as F;
    match f {
        F::Hdr => formats::HDR,
        F::GBuffer => formats::GBUFFER,
        F::Encoded => formats::ENCODED,
        F::Peel => formats::PEEL,
        F::Mask => formats::MASK,
        F::SceneDepth => formats::SCENE_DEPTH,
        F::DepthStencil => ctx.depth_stencil_format(),
        F::ShadowDepth => formats::SHADOW_DEPTH,
    }
}

fn build(ctx: &Context, layout: &PipelineLayout, key: &PipelineKey) -> Result<Pipeline> {
    let fixed = key.fixed.state();
    let (vertex, geometry, fragment) = program_shaders(key, &fixed);
    let a = &key.attachments;
    // The preset's blend is the first attachment's; the G-buffer's are overwritten.
    let colors: Vec<ColorTarget> = a
        .colors()
        .enumerate()
        .map(|(i, f)| {
            let blend = if i == 0 { fixed.blend } else { Blend::None };
            ColorTarget::written(format_of(ctx, f), blend)
        })
        .collect();
    let mut desc = PipelineDesc::new(fixed, key.program.vertex_format())
        .named(format!("{:?} {:?}", key.program, key.fixed))
        .shaders(vertex, fragment)
        .specialized(&key.constants())
        .targets(&colors, a.depth.map(|f| format_of(ctx, f)), a.samples);
    if let Some(g) = geometry {
        desc = desc.geometry(g);
    }
    Pipeline::new(ctx, layout, &desc)
}

type Shaders = (&'static [u8], Option<&'static [u8]>, Option<&'static [u8]>);

/// The vertex, geometry and fragment stages of `key`'s program.
fn program_shaders(key: &PipelineKey, fixed: &FixedFunction) -> Shaders {
    use shaders::*;
    let multisampled = key.frame_samples > 1;
    let pick = |plain, triangles| match key.triangles {
        true => triangles,
        false => plain,
    };
    let frag = |vertex, f| (vertex, None, Some(f));
    // glTF MASK: the programs without a fragment stage of their own take alpha_mask.frag's
    // (a masked caster reads its record per draw: scene.vert, not the instanced build).
    if key.masked {
        match key.program {
            Program::ShadowDepth => return frag(SCENE_VERT, ALPHA_MASK_CASTER_FRAG),
            Program::PlanarShadow => return frag(PLANAR_VERT, ALPHA_MASK_CASTER_FRAG),
            Program::SurfaceDepthStencil => return frag(SCENE_VERT, ALPHA_MASK_FRAG),
            Program::PeelDepth => return frag(SCENE_VERT, PEEL_DEPTH_MASKED_FRAG),
            Program::LayerCount => return frag(SCENE_VERT, LAYER_COUNT_MASKED_FRAG),
            _ => {}
        }
    }
    match key.program {
        Program::ShadowDepth => (SHADOW_DEPTH_VERT, None, None),
        Program::DepthAmbient => frag(
            SCENE_VERT,
            pick(DEPTH_AMBIENT_FRAG, DEPTH_AMBIENT_TRIANGLES_FRAG),
        ),
        Program::GBuffer => frag(SCENE_VERT, pick(GBUFFER_FRAG, GBUFFER_TRIANGLES_FRAG)),
        Program::ForwardEncoded => forward(
            key,
            fixed,
            [
                FORWARD_ENCODED_FRAG,
                FORWARD_ENCODED_TRIANGLES_FRAG,
                FORWARD_ENCODED_PER_VERTEX_FRAG,
            ],
        ),
        Program::ForwardLighting => forward(
            key,
            fixed,
            [
                FORWARD_LIGHTING_FRAG,
                FORWARD_LIGHTING_TRIANGLES_FRAG,
                FORWARD_LIGHTING_PER_VERTEX_FRAG,
            ],
        ),
        Program::Transparent => forward(
            key,
            fixed,
            [
                TRANSPARENT_FRAG,
                TRANSPARENT_TRIANGLES_FRAG,
                TRANSPARENT_PER_VERTEX_FRAG,
            ],
        ),
        Program::DeferredLighting => frag(FULLSCREEN_VERT, DEFERRED_LIGHTING_FRAG),
        Program::DeferredEncode => frag(FULLSCREEN_VERT, DEFERRED_ENCODE_FRAG),
        Program::Encode => frag(
            FULLSCREEN_VERT,
            if multisampled {
                ENCODE_MS_FRAG
            } else {
                ENCODE_FRAG
            },
        ),
        Program::SurfaceDepthStencil => (SCENE_VERT, None, None),
        Program::FullScreenDepthStencil => (FULLSCREEN_VERT, None, None),
        Program::Volume => (VOLUME_VERT, None, None),
        Program::PlanarShadow => (PLANAR_VERT, None, None),
        Program::Darken => frag(FULLSCREEN_VERT, DARKEN_FRAG),
        Program::CompositeMirror => frag(
            FULLSCREEN_VERT,
            match multisampled {
                true => COMPOSITE_MIRROR_MULTISAMPLE_FRAG,
                false => COMPOSITE_MIRROR_FRAG,
            },
        ),
        Program::PeelDepth => frag(SCENE_VERT, PEEL_DEPTH_FRAG),
        Program::PeelStore => frag(FULLSCREEN_VERT, PEEL_STORE_FRAG),
        Program::LayerCount => frag(SCENE_VERT, LAYER_COUNT_FRAG),
        Program::Resolve => frag(FULLSCREEN_VERT, RESOLVE_FRAG),
        Program::GlassLit => frag(FULLSCREEN_VERT, GLASS_LIT_FRAG),
        Program::Background => frag(BACKGROUND_VERT, BACKGROUND_FRAG),
    }
}

/// The shaders of a lit program that draws the scene: Phong (and mixed) variants evaluate
/// per pixel (`fragment[0]`, or `[1]` when a flat, Gouraud or textured surface fetches its
/// triangle); a flat or Gouraud variant evaluates its terms per vertex (gouraud.vert) or
/// per triangle (flat.geom) and the fragment stage multiplies by visibility (`[2]`).
///
/// A geometry stage moves llvmpipe's vertex pipeline off the path the depth step takes, and
/// the depth it rasterises is no longer bit-equal to that step's (measured: depth EQUAL then
/// fails on whole triangles at 4 samples), so flat uses it only where the depth test is not
/// EQUAL (the one-pass frame, sorted transparency); steps that test EQUAL evaluate flat per
/// pixel.
fn forward(key: &PipelineKey, fixed: &FixedFunction, fragment: [&'static [u8]; 3]) -> Shaders {
    let equal = fixed.depth_test == Some(Compare::Equal);
    let per_vertex = match key.specialization {
        // A per-pixel alpha reads the triangle's coordinates per pixel.
        _ if key.alpha_modes() != 0 => None,
        Specialization::Lit(v) => v.per_vertex(),
        Specialization::Output(_) => None,
    };
    match per_vertex {
        Some(Shading::Gouraud) => (shaders::GOURAUD_VERT, None, Some(fragment[2])),
        Some(Shading::Flat) if !equal => (
            shaders::SCENE_VERT,
            Some(shaders::FLAT_GEOM),
            Some(fragment[2]),
        ),
        _ if key.triangles => (shaders::SCENE_VERT, None, Some(fragment[1])),
        _ => (shaders::SCENE_VERT, None, Some(fragment[0])),
    }
}

/// Builds `keys` on up to PIPELINE_BUILD_THREADS threads at once: each takes the driver a
/// long time (lavapipe: 50-90 ms for a lit one, translating and optimising a large shader),
/// all of it on the calling thread, and a frame often needs several.
fn build_in_parallel(
    ctx: &Context,
    layout: &PipelineLayout,
    keys: Vec<PipelineKey>,
) -> Result<Vec<(PipelineKey, Pipeline)>> {
    // Asked only when there is work to share: it reads the cgroup's limits (0.1 ms).
    let threads = match keys.len() {
        0 | 1 => 1,
        _ => std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(PIPELINE_BUILD_THREADS),
    };
    let build_all = |mine: Vec<PipelineKey>| -> Result<Vec<(PipelineKey, Pipeline)>> {
        mine.into_iter()
            .map(|key| Ok((key, build(ctx, layout, &key)?)))
            .collect()
    };
    if threads <= 1 {
        return build_all(keys);
    }
    // Thread t builds keys t, t + threads, ...: an even share whatever the order.
    let results: Vec<Result<Vec<_>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let mine: Vec<_> = keys.iter().copied().skip(t).step_by(threads).collect();
                scope.spawn(move || build_all(mine))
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
