//! The additive lighting passes (L9 summed over lights): depth EQUAL against pass 1,
//! blending ONE + ONE. The lights that need no stencil (none, map, pcf) are looped in one
//! fragment shader, one pass for all; a volume or planar light gets a pass of its own,
//! drawn where the stencil's count bits are 0.
//!
//! One shader, specialised per pipeline (shaders-glsl/include/variant.glsl): objects are
//! drawn grouped by (BRDF, shading model), and each group's pipeline fixes those two and
//! what the pass's lights need (their kinds, shadow maps, shadows), so no pixel pays for a
//! model it does not use. Variants are built when a scene is prepared, never mid-frame.

use super::draw_objects;
use crate::render::gpu::Push;
use crate::render::gpu_scene::GpuScene;
use crate::render::shaders;
use crate::vk::{Blend, Cmd, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;
use std::collections::HashMap;

/// The lights one lighting pass adds (GPU order `first..first + count`) and what the shader
/// must be able to do for them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LightSet {
    pub first: u32,
    pub count: u32,
    /// Bit (1 << kind code) for each light kind in the set.
    pub kinds: u32,
    /// Some light attenuates with distance (L6 or L7).
    pub attenuation: bool,
    /// Some light uses a shadow map (map or pcf).
    pub shadow_maps: bool,
    /// Some light has shadows of any technique.
    pub shadows: bool,
    /// Drawn only where the stencil's count bits are 0 (a volume light's own pass).
    pub stencilled: bool,
}

/// What a lighting pass writes: lit colour, or visibility as grey (the shadow-mask view).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightingOutput {
    Lit = 0,
    ShadowMask = 1,
}

/// One specialisation of the lighting shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Variant {
    brdf: u32,
    shading: u32,
    kinds: u32,
    attenuation: bool,
    shadow_maps: bool,
    shadows: bool,
    stencilled: bool,
}

impl Variant {
    fn of(set: &LightSet, brdf: u32, shading: u32) -> Variant {
        let LightSet {
            kinds,
            attenuation,
            shadow_maps,
            shadows,
            stencilled,
            ..
        } = *set;
        Variant {
            brdf,
            shading,
            kinds,
            attenuation,
            shadow_maps,
            shadows,
            stencilled,
        }
    }

    /// The constants of variant.glsl, in constant_id order.
    fn constants(&self) -> [u32; 6] {
        let flags = [self.shadow_maps, self.shadows, self.attenuation].map(u32::from);
        [
            self.brdf,
            self.shading,
            self.kinds,
            flags[0],
            flags[1],
            flags[2],
        ]
    }
}

pub struct LightingPass {
    samples: u32,
    pipelines: HashMap<Variant, Pipeline>,
}

impl LightingPass {
    pub fn new(samples: u32) -> LightingPass {
        LightingPass {
            samples,
            pipelines: HashMap::new(),
        }
    }

    /// Builds the variants that drawing `sets` over `gpu`'s objects needs (once each).
    pub fn prepare(
        &mut self,
        ctx: &Context,
        layout: &PipelineLayout,
        gpu: &GpuScene,
        sets: &[LightSet],
    ) -> Result<()> {
        for set in sets {
            for d in &gpu.draws {
                let v = Variant::of(set, d.brdf, d.shading);
                if self.pipelines.contains_key(&v) {
                    continue;
                }
                let desc = if v.stencilled {
                    PipelineDesc::additive_light_stencilled()
                } else {
                    PipelineDesc::additive_light()
                };
                let color = ColorTarget {
                    format: shaders::HDR_FORMAT,
                    blend: Blend::Additive,
                    write: true,
                };
                let desc = desc
                    .named(format!("lighting {v:?}"))
                    .shaders(shaders::SCENE_VERT, Some(shaders::LIGHTING_FRAG))
                    .specialized(&v.constants())
                    .targets(Some(color), Some(ctx.depth_stencil_format()), self.samples);
                self.pipelines.insert(v, Pipeline::new(ctx, layout, &desc)?);
            }
        }
        Ok(())
    }

    /// Adds the lights of `set` to every object, one specialised pipeline per group.
    pub fn record(&self, cmd: &Cmd, gpu: &GpuScene, set: &LightSet, output: LightingOutput) {
        let push = Push {
            first_light: set.first,
            light_count: set.count,
            shadow_layer: 0,
            mode: output as u32,
        };
        for &(brdf, shading) in &gpu.draw_groups {
            let pipeline = &self.pipelines[&Variant::of(set, brdf, shading)];
            draw_objects(cmd, gpu, pipeline, push, true, |d| {
                (d.brdf, d.shading) == (brdf, shading)
            });
        }
    }
}
