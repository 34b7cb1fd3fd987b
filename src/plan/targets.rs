//! The images a frame renders into, as the plan needs them: each by its role
//! ([`Target`]) with its format and samples, and [`TargetSize`], which decides which exist
//! and how large, for every backend (`FramePlan::target_size`).

/// An image of the frame, by its role.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Target {
    /// The linear HDR target the camera's view is lit into.
    Hdr,
    /// L1: what a mirror's reflected view is lit into, before the mirror adds ks times it.
    Reflection,
    /// The finished 8-bit codes.
    Encoded,
    /// The G-buffer's two images (shaders-glsl/include/gbuffer.glsl).
    GBufferA,
    GBufferB,
    /// The scene's depth, with the stencil in multi-step frames.
    Depth,
    /// T4 `exact`: the depth of the layer being peeled.
    Peel,
    /// T4 `exact`: per pixel, how many transparent fragments lie in front of the opaque
    /// scene (a count in codes of the 8-bit value, `plan/peel.rs`), read back before the
    /// view's first layer is peeled.
    LayerCount,
    /// D2: every shadow-map layer, in one array image.
    Atlas,
    /// Shadows on glass, `sorted`: the nearest depth of the one transparent object whose
    /// stencilled lights are being counted, and their counts (1 sample at any msaa: a
    /// transparent fragment is shaded once, at the pixel's centre).
    GlassDepth,
    /// Shadows on glass: per stencilled light (a layer each, `GpuLight::shadow.x`), 1 where
    /// its count left the transparent surface being shaded lit, else 0.
    GlassLit,
    /// The HDR target's samples averaged (4 samples), for the linear readback.
    Linear,
}

/// The format of a target, by what it holds (each backend names its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// RGBA, 32-bit float: the linear targets.
    Hdr,
    /// RGBA, 32-bit unsigned words.
    GBuffer,
    /// RGBA, 8-bit unsigned codes.
    Encoded,
    /// One 32-bit float.
    Peel,
    /// One 8-bit unsigned normalised value: a stencilled light's lit mask, T4's layer
    /// counts (one code a fragment).
    Mask,
    /// 32-bit depth, no stencil: the one-pass frame's.
    SceneDepth,
    /// 32-bit depth and 8-bit stencil.
    DepthStencil,
    /// 32-bit depth: shadow maps.
    ShadowDepth,
}

impl Target {
    pub fn format(self, size: &TargetSize) -> Format {
        match self {
            Target::Hdr | Target::Reflection | Target::Linear => Format::Hdr,
            Target::GBufferA | Target::GBufferB => Format::GBuffer,
            Target::Encoded => Format::Encoded,
            Target::Peel => Format::Peel,
            Target::GlassLit | Target::LayerCount => Format::Mask,
            Target::Depth if size.stencil => Format::DepthStencil,
            Target::GlassDepth => Format::DepthStencil,
            Target::Depth => Format::SceneDepth,
            Target::Atlas => Format::ShadowDepth,
        }
    }

    /// The frame's samples for the scene's targets, 1 for the others.
    pub fn samples(self, size: &TargetSize) -> u32 {
        match self {
            Target::Hdr | Target::Reflection | Target::Depth => size.samples,
            _ => 1,
        }
    }
}

/// What decides a frame's targets: a change of any of these makes them again, and only
/// them (a larger set, made once, serves a frame that needs less: [`TargetSize::holds`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TargetSize {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// A multi-step frame: the scene depth has the stencil and the steps add into the HDR
    /// target (the one-pass frame has neither).
    pub stencil: bool,
    pub gbuffer: bool,
    /// A mirror's reflection is drawn (L1): a second HDR target holds it.
    pub reflection: bool,
    /// T4 `exact` peels transparent layers: a peel layer holds one layer's depth, and the
    /// layer counts how many layers there are.
    pub peel: bool,
    /// The linear image is read back at 4 samples: a 1-sample target holds their average.
    pub linear: bool,
    /// Shadows on glass: the layers of the glass-lit mask (one per stencilled light; 0:
    /// none is made, and a 1-texel stand-in is bound where shaders declare it).
    pub glass_layers: u32,
    /// Shadows on glass in `sorted` order: the glass depth target.
    pub glass_depth: bool,
}

impl TargetSize {
    /// The glass-lit mask's width, height and layers, and its name: a 1-texel stand-in in
    /// a frame without stencilled lights on glass, since transparent.frag declares the mask
    /// in every frame.
    pub fn glass_lit(&self) -> ((u32, u32, u32), &'static str) {
        match self.glass_layers {
            0 => ((1, 1, 1), "no glass-lit mask"),
            layers => ((self.width, self.height, layers), "glass-lit mask"),
        }
    }

    /// Whether targets made for `self` serve a frame that needs `needed`: the same size,
    /// samples and depth format, and every optional target it needs (one made once stays,
    /// so that a debug view's frame does not make them all again).
    pub fn holds(&self, needed: &TargetSize) -> bool {
        let has = |mine: bool, asked: bool| mine || !asked;
        (self.width, self.height, self.samples, self.stencil)
            == (needed.width, needed.height, needed.samples, needed.stencil)
            && has(self.gbuffer, needed.gbuffer)
            && has(self.reflection, needed.reflection)
            && has(self.peel, needed.peel)
            && has(self.linear, needed.linear)
            && self.glass_layers >= needed.glass_layers
            && has(self.glass_depth, needed.glass_depth)
    }
}
