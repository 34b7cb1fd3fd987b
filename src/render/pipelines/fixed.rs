//! The pipelines no light variant changes, one set per sample count and output: the
//! camera's ([`Fixed`]) and those L1's mirrors add ([`MirrorFixed`]), and D1's flattened
//! casters without the clip or the lift.

use super::{shaders, where_drawn, OutputVariant};
use crate::config::{PLANAR_LIFT_DEPTH_BIAS_CONSTANT, PLANAR_LIFT_DEPTH_BIAS_SLOPE};
use crate::vk::{
    formats, Blend, ColorTarget, Context, Format, Pipeline, PipelineDesc, PipelineLayout,
};
use crate::Result;

/// D1's lift (`planar_lift`), where a flattened caster is depth-tested at all.
const PLANAR_LIFT: (f32, f32) = (
    PLANAR_LIFT_DEPTH_BIAS_CONSTANT,
    PLANAR_LIFT_DEPTH_BIAS_SLOPE,
);

/// The pipelines of one sample count that no variant changes.
pub struct Fixed {
    pub depth_ambient: Pipeline,
    /// 1 sample only: the depth step of deferred frames, for Phong-shaded draws and for
    /// flat or Gouraud ones (which also store their triangle: gl_PrimitiveID).
    pub gbuffer: Option<[Pipeline; 2]>,
    pub stencil_clear: Pipeline,
    pub volume_depth_fail: Pipeline,
    pub volume_depth_pass: Pipeline,
    /// D1: the planar bit set and cleared on a receiver's pixels, and the flattened casters.
    pub planar_mark: Pipeline,
    pub planar_unmark: Pipeline,
    pub planar_shadow: Pipeline,
    /// D1 darken: the HDR target times planar_darken where the counts are not 0.
    pub planar_darken: Pipeline,
    pub encode: Pipeline,
}

/// The pipelines of one sample count that L1's mirrors add: marking, the depth reset, the
/// composite, and the reflected view's depth step (restricted to the marked pixels).
pub struct MirrorFixed {
    pub mark: Pipeline,
    pub reset_depth: Pipeline,
    pub restore_depth: Pipeline,
    pub composite: Pipeline,
    pub depth_ambient: Pipeline,
    /// As `Fixed::gbuffer`, in the mirror.
    pub gbuffer: Option<[Pipeline; 2]>,
}

/// Builds the fixed pipelines of one sample count and output.
struct Builder<'a> {
    ctx: &'a Context,
    layout: &'a PipelineLayout,
    samples: u32,
    constants: [u32; 12],
}

impl<'a> Builder<'a> {
    fn new(
        ctx: &'a Context,
        layout: &'a PipelineLayout,
        samples: u32,
        output: OutputVariant,
    ) -> Builder<'a> {
        Builder {
            ctx,
            layout,
            samples,
            constants: output.constants(),
        }
    }

    fn build(&self, desc: PipelineDesc, colors: &[ColorTarget]) -> Result<Pipeline> {
        let ds = Some(self.ctx.depth_stencil_format());
        let desc = desc
            .specialized(&self.constants)
            .targets(colors, ds, self.samples);
        Pipeline::new(self.ctx, self.layout, &desc)
    }

    /// Stencil writers leave the colour attachment of their rendering untouched.
    fn stencil_only(&self, desc: PipelineDesc) -> Result<Pipeline> {
        self.build(desc, &[ColorTarget::untouched(formats::HDR)])
    }

    /// D1's flattened casters, clipped to their receiver's mark and lifted, or not.
    fn planar_shadow(&self, clip: bool, lift: bool) -> Result<Pipeline> {
        self.stencil_only(
            PipelineDesc::stencil_planar_shadow(clip, lift.then_some(PLANAR_LIFT))
                .shaders(shaders::PLANAR_VERT, None),
        )
    }

    /// The depth step's pipelines, the camera's or (`in_mirror`) a reflected view's: depth +
    /// ambient, and at 1 sample the G-buffer writers for Phong-shaded draws and for flat or
    /// Gouraud ones.
    fn depth_steps(&self, in_mirror: bool) -> Result<(Pipeline, Option<[Pipeline; 2]>)> {
        let desc = |name: &str, frag| {
            where_drawn(
                PipelineDesc::opaque()
                    .named(name)
                    .shaders(shaders::SCENE_VERT, Some(frag)),
                in_mirror,
            )
        };
        let hdr = [ColorTarget::written(formats::HDR, Blend::None)];
        let gbuffer_targets: [ColorTarget; 3] = [formats::HDR, formats::GBUFFER, formats::GBUFFER]
            .map(|f: Format| ColorTarget::written(f, Blend::None));
        let depth_ambient =
            self.build(desc("depth + ambient", shaders::DEPTH_AMBIENT_FRAG), &hdr)?;
        let gbuffer = match self.samples {
            1 => Some([
                self.build(
                    desc("depth + ambient + G-buffer", shaders::GBUFFER_FRAG),
                    &gbuffer_targets,
                )?,
                self.build(
                    desc(
                        "depth + ambient + G-buffer with triangles",
                        shaders::GBUFFER_TRIANGLES_FRAG,
                    ),
                    &gbuffer_targets,
                )?,
            ]),
            _ => None,
        };
        Ok((depth_ambient, gbuffer))
    }
}

impl Fixed {
    pub(super) fn new(
        ctx: &Context,
        layout: &PipelineLayout,
        samples: u32,
        output: OutputVariant,
    ) -> Result<Fixed> {
        let b = Builder::new(ctx, layout, samples, output);
        let encode_frag = if samples == 4 {
            shaders::ENCODE_MS_FRAG
        } else {
            shaders::ENCODE_FRAG
        };
        let (depth_ambient, gbuffer) = b.depth_steps(false)?;
        Ok(Fixed {
            depth_ambient,
            gbuffer,
            stencil_clear: b.stencil_only(
                PipelineDesc::stencil_clear_counts().shaders(shaders::FULLSCREEN_VERT, None),
            )?,
            volume_depth_fail: b.stencil_only(
                PipelineDesc::stencil_volume_depth_fail().shaders(shaders::VOLUME_VERT, None),
            )?,
            volume_depth_pass: b.stencil_only(
                PipelineDesc::stencil_volume_depth_pass().shaders(shaders::VOLUME_VERT, None),
            )?,
            planar_mark: b.stencil_only(
                PipelineDesc::stencil_planar_receiver(true).shaders(shaders::SCENE_VERT, None),
            )?,
            planar_unmark: b.stencil_only(
                PipelineDesc::stencil_planar_receiver(false).shaders(shaders::SCENE_VERT, None),
            )?,
            planar_shadow: b.planar_shadow(true, true)?,
            planar_darken: b.build(
                PipelineDesc::darken_planar_shadows()
                    .shaders(shaders::FULLSCREEN_VERT, Some(shaders::DARKEN_FRAG)),
                &[ColorTarget::written(formats::HDR, Blend::Multiply)],
            )?,
            // The encoded target alone: no depth, one sample.
            encode: Pipeline::new(
                ctx,
                layout,
                &PipelineDesc::fullscreen()
                    .named("encode")
                    .shaders(shaders::FULLSCREEN_VERT, Some(encode_frag))
                    .specialized(&output.constants())
                    .targets(
                        &[ColorTarget::written(formats::ENCODED, Blend::None)],
                        None,
                        1,
                    ),
            )?,
        })
    }
}

impl MirrorFixed {
    pub(super) fn new(
        ctx: &Context,
        layout: &PipelineLayout,
        samples: u32,
        output: OutputVariant,
    ) -> Result<MirrorFixed> {
        let b = Builder::new(ctx, layout, samples, output);
        let composite_frag = match samples {
            1 => shaders::COMPOSITE_MIRROR_FRAG,
            _ => shaders::COMPOSITE_MIRROR_MULTISAMPLE_FRAG,
        };
        let (depth_ambient, gbuffer) = b.depth_steps(true)?;
        Ok(MirrorFixed {
            mark: b.stencil_only(
                PipelineDesc::stencil_mark_mirror().shaders(shaders::SCENE_VERT, None),
            )?,
            reset_depth: b.stencil_only(
                PipelineDesc::reset_depth_in_mirror().shaders(shaders::FULLSCREEN_VERT, None),
            )?,
            restore_depth: b.stencil_only(
                PipelineDesc::restore_depth_in_mirror().shaders(shaders::SCENE_VERT, None),
            )?,
            composite: b.build(
                PipelineDesc::composite_mirror()
                    .shaders(shaders::FULLSCREEN_VERT, Some(composite_frag)),
                &[ColorTarget::written(formats::HDR, Blend::Additive)],
            )?,
            depth_ambient,
            gbuffer,
        })
    }
}

/// T4 `exact`'s depth peeling (1 sample), the camera's or (`in_mirror`) a reflected view's.
pub struct PeelFixed {
    /// Step 1: the layer's farthest depth into the peel layer.
    pub depth: Pipeline,
    /// Step 2: the peel layer's depth as the scene's.
    pub store: Pipeline,
}

impl PeelFixed {
    pub(super) fn new(
        ctx: &Context,
        layout: &PipelineLayout,
        output: OutputVariant,
        in_mirror: bool,
    ) -> Result<PeelFixed> {
        let b = Builder::new(ctx, layout, 1, output);
        Ok(PeelFixed {
            depth: b.build(
                where_drawn(PipelineDesc::peel_depth(), in_mirror)
                    .shaders(shaders::SCENE_VERT, Some(shaders::PEEL_DEPTH_FRAG)),
                &[ColorTarget::written(formats::PEEL, Blend::Max)],
            )?,
            store: b.build(
                where_drawn(PipelineDesc::peel_store(), in_mirror)
                    .shaders(shaders::FULLSCREEN_VERT, Some(shaders::PEEL_STORE_FRAG)),
                &[],
            )?,
        })
    }
}

/// D1's flattened casters as `planar_clip` and `planar_lift` ask (`Fixed::planar_shadow`
/// holds the default, both on).
pub(super) fn planar_shadow(
    ctx: &Context,
    layout: &PipelineLayout,
    samples: u32,
    output: OutputVariant,
    clip: bool,
    lift: bool,
) -> Result<Pipeline> {
    Builder::new(ctx, layout, samples, output).planar_shadow(clip, lift)
}
