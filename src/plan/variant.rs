//! The specialisations a frame plan's pipelines take (shaders-glsl/include/variant.glsl,
//! output.glsl): what the frame outputs, and for the shaders that evaluate lights the
//! models and lights of what they draw, so that no pixel pays for a model it does not use
//! (llvmpipe runs every branch). Both backends set these constants: ash as
//! `VkSpecializationInfo`, wgpu in the SPIR-V before naga reads it.

use super::draw::DrawGroup;
use super::lights::LightSet;
use super::packet::Output;
use crate::codes::{DebugView, Shading};
use crate::config::{
    MAX_PER_VERTEX_LIGHTS, MAX_UNROLLED_LIGHTS, TEXTURES_ALL, TEXTURES_NONE, TEXTURES_SOME,
};

/// What a frame outputs: output.glsl's constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct OutputVariant {
    pub debug: u32,
    pub tonemap: u32,
    pub encoding: u32,
    /// The scene has an `[environment]` (include/environment.glsl): the programs that add
    /// the ambient term add the environment's too.
    pub environment: bool,
}

impl OutputVariant {
    pub fn of(output: &Output) -> OutputVariant {
        OutputVariant {
            debug: DebugView::code_of(output.debug),
            tonemap: output.tonemap.gpu_code(),
            encoding: output.encoding.gpu_code(),
            environment: output.environment,
        }
    }

    /// Constants 0-5 and 9-14 (variant.glsl) unset, 6-8 and 15 this output's.
    pub fn constants(&self) -> [u32; 16] {
        let mut c = [0; 16];
        c[6..9].copy_from_slice(&[self.debug, self.tonemap, self.encoding]);
        c[15] = self.environment as u32;
        c
    }
}

/// One specialisation of a shader that evaluates lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    /// Bit (1 << code) per BRDF and per shading model of the surfaces drawn.
    pub brdfs: u32,
    pub shadings: u32,
    pub kinds: u32,
    pub attenuation: bool,
    pub range: bool,
    pub shadow_maps: bool,
    pub shadows: bool,
    /// The step's light count when it is fixed in the shader (0: read at run time).
    pub count: u32,
    /// Some surface is two-sided: flat and Gouraud evaluate both sides' terms.
    pub two_sided: bool,
    /// Some surface is one-sided (with `two_sided`: each vertex reads its material's flag).
    pub one_sided: bool,
    /// Some surface has a kd texture, whose texel is known per pixel only.
    pub textured: bool,
    /// Some surface has none (with `textured`: each pixel reads its material's flag).
    pub untextured: bool,
    /// `LightSet::map_features`: the parts of the shadow-map lookup compiled in.
    pub map_features: u32,
    pub output: OutputVariant,
}

impl Variant {
    /// For `lights` (none: the ambient term alone) on surfaces of these models.
    pub fn new(lights: Option<&LightSet>, groups: &[DrawGroup], output: OutputVariant) -> Variant {
        let none = LightSet {
            first: 0,
            count: 0,
            kinds: 0,
            attenuation: false,
            range: false,
            shadow_maps: false,
            shadows: false,
            map_features: 0,
        };
        let s = lights.unwrap_or(&none);
        Variant {
            brdfs: groups.iter().fold(0, |m, g| m | 1 << g.brdf.gpu_code()),
            shadings: groups.iter().fold(0, |m, g| m | 1 << g.shading.gpu_code()),
            two_sided: groups.iter().any(|g| g.two_sided),
            one_sided: groups.iter().any(|g| !g.two_sided),
            textured: groups.iter().any(|g| g.textured),
            untextured: groups.iter().any(|g| !g.textured),
            map_features: s.map_features,
            kinds: s.kinds,
            attenuation: s.attenuation,
            range: s.range,
            shadow_maps: s.shadow_maps,
            shadows: s.shadows,
            count: if s.count <= MAX_UNROLLED_LIGHTS {
                s.count
            } else {
                0
            },
            output,
        }
    }

    /// The one shading model whose terms a forward step can evaluate before the fragment
    /// stage (include/vertex_terms.glsl): flat or Gouraud alone, with no more shadowed
    /// lights than there are varyings for, and not under the shadow-mask view (which sums
    /// visibility alone), on untextured surfaces. Other variants evaluate the triangle's
    /// corners per pixel.
    pub fn per_vertex(&self) -> Option<Shading> {
        if self.textured {
            return None;
        }
        let only = |s: Shading| self.shadings == 1 << s.gpu_code();
        let shading = [Shading::Flat, Shading::Gouraud]
            .into_iter()
            .find(|&s| only(s))?;
        let slots = !self.shadows || (1..=MAX_PER_VERTEX_LIGHTS).contains(&self.count);
        let lights = self.kinds != 0;
        let debug = [DebugView::ShadowMask, DebugView::Cascades]
            .iter()
            .any(|&d| self.output.debug == DebugView::code_of(Some(d)));
        // The environment is evaluated where the surface is built, in the fragment stage.
        let environment = self.output.environment;
        (slots && lights && !debug && !environment).then_some(shading)
    }

    /// The constants of variant.glsl and output.glsl, in constant_id order.
    pub fn constants(&self) -> [u32; 16] {
        let flags = [self.shadow_maps, self.shadows, self.attenuation].map(u32::from);
        let mut c = self.output.constants();
        c[..6].copy_from_slice(&[
            self.brdfs,
            self.shadings,
            self.kinds,
            flags[0],
            flags[1],
            flags[2],
        ]);
        c[9] = self.range as u32;
        c[10] = self.count;
        c[11] = self.two_sided as u32;
        c[12] = self.map_features;
        c[13] = match (self.textured, self.untextured) {
            (false, _) => TEXTURES_NONE,
            (true, false) => TEXTURES_ALL,
            (true, true) => TEXTURES_SOME,
        };
        c[14] = self.one_sided as u32;
        c
    }
}
