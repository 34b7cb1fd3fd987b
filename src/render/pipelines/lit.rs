//! The pipelines that evaluate lights: which (pass, variant) pairs a plan draws with, how
//! each is built, and which shaders a forward step's surfaces take.

use super::shaders;
use super::{LitPass, OutputVariant, Variant};
use crate::codes::Shading;
use crate::plan::{FramePacket, FramePlan, LightSet, Step, Surfaces};
use crate::scene::Transparency;
use crate::vk::{formats, Blend, ColorTarget, Context, Pipeline, PipelineDesc, PipelineLayout};
use crate::Result;

/// Each (pass, variant) a plan draws with: forward steps one per draw group, deferred ones
/// one for all the surfaces in view.
pub fn lit_pipelines(plan: &FramePlan, packet: &FramePacket) -> Vec<(LitPass, Variant)> {
    let samples = packet.output().samples;
    let output = OutputVariant::of(&packet.output());
    let groups = &packet.draw_groups;
    let per_group = |pass, lights: Option<LightSet>| {
        groups.iter().map(move |g| {
            (
                pass,
                Variant::new(lights.as_ref(), std::slice::from_ref(g), output),
            )
        })
    };
    let mut out = vec![];
    for step in &plan.steps {
        match step {
            Step::ForwardEncoded { lights, .. } => {
                out.extend(per_group(LitPass::ForwardEncoded, *lights))
            }
            Step::Lighting {
                view,
                lights,
                surfaces: Surfaces::Forward,
                stencilled,
                ..
            } => out.extend(per_group(
                LitPass::Forward {
                    samples,
                    stencilled: *stencilled,
                    in_mirror: packet.views[*view as usize].in_mirror,
                },
                Some(*lights),
            )),
            Step::Lighting {
                view,
                lights,
                surfaces: Surfaces::Deferred,
                stencilled,
                ..
            } => out.push((
                LitPass::Deferred {
                    stencilled: *stencilled,
                    in_mirror: packet.views[*view as usize].in_mirror,
                },
                Variant::new(Some(lights), groups, output),
            )),
            Step::Encode {
                lights: lights @ Some(_),
            } => out.push((
                LitPass::DeferredEncode,
                Variant::new(lights.as_ref(), groups, output),
            )),
            Step::Transparency {
                view,
                lights,
                peel_layers,
            } => {
                let in_mirror = packet.views[*view as usize].in_mirror;
                for t in packet.transparent_of(*view) {
                    let variant =
                        Variant::new(lights.as_ref(), std::slice::from_ref(&t.draw.group), output);
                    // Exact frames draw both: each peeled layer, then what lies nearer.
                    let peeled: &[bool] = match peel_layers {
                        0 => &[false],
                        _ => &[true, false],
                    };
                    for &peeled in peeled {
                        let pass = LitPass::Transparent {
                            samples,
                            in_mirror,
                            equation: t.blend.equation,
                            peeled,
                        };
                        out.push((pass, variant));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

pub(super) fn build_lit(
    ctx: &Context,
    layout: &PipelineLayout,
    pass: LitPass,
    variant: Variant,
) -> Result<Pipeline> {
    // A one-pass frame has no stencil step: its depth has no stencil either.
    let ds = Some(match pass {
        LitPass::ForwardEncoded => formats::SCENE_DEPTH,
        _ => ctx.depth_stencil_format(),
    });
    let additive = [ColorTarget::written(formats::HDR, Blend::Additive)];
    let encoded = [ColorTarget::written(formats::ENCODED, Blend::None)];
    let interpolated = [ColorTarget::written(formats::HDR, Blend::Interpolated)];
    let filtered = [ColorTarget::written(formats::HDR, Blend::Filtered)];
    let (desc, colors, samples): (PipelineDesc, &[ColorTarget], u32) = match pass {
        LitPass::ForwardEncoded => (
            forward_shaders(
                PipelineDesc::opaque(),
                variant,
                [
                    shaders::FORWARD_ENCODED_FRAG,
                    shaders::FORWARD_ENCODED_TRIANGLES_FRAG,
                    shaders::FORWARD_ENCODED_PER_VERTEX_FRAG,
                ],
            ),
            &encoded,
            1,
        ),
        LitPass::Forward {
            samples,
            stencilled,
            in_mirror,
        } => (
            forward_shaders(
                where_drawn(
                    match stencilled {
                        true => PipelineDesc::additive_light_stencilled(),
                        false => PipelineDesc::additive_light(),
                    },
                    in_mirror,
                ),
                variant,
                [
                    shaders::FORWARD_LIGHTING_FRAG,
                    shaders::FORWARD_LIGHTING_TRIANGLES_FRAG,
                    shaders::FORWARD_LIGHTING_PER_VERTEX_FRAG,
                ],
            ),
            &additive,
            samples,
        ),
        LitPass::Deferred {
            stencilled,
            in_mirror,
        } => (
            where_drawn(
                match stencilled {
                    true => PipelineDesc::fullscreen_over_surfaces_stencilled(),
                    false => PipelineDesc::fullscreen_over_surfaces(),
                },
                in_mirror,
            )
            .shaders(
                shaders::FULLSCREEN_VERT,
                Some(shaders::DEFERRED_LIGHTING_FRAG),
            ),
            &additive,
            1,
        ),
        LitPass::DeferredEncode => (
            PipelineDesc::fullscreen_over_surfaces().shaders(
                shaders::FULLSCREEN_VERT,
                Some(shaders::DEFERRED_ENCODE_FRAG),
            ),
            &encoded,
            1,
        ),
        LitPass::Transparent {
            samples,
            in_mirror,
            equation,
            peeled,
        } => (
            forward_shaders(
                where_drawn(PipelineDesc::transparent(peeled), in_mirror),
                variant,
                [
                    shaders::TRANSPARENT_FRAG,
                    shaders::TRANSPARENT_TRIANGLES_FRAG,
                    shaders::TRANSPARENT_PER_VERTEX_FRAG,
                ],
            ),
            match equation {
                Transparency::Interpolated => &interpolated,
                Transparency::Filtered => &filtered,
            },
            samples,
        ),
    };
    let desc = desc
        .named(format!("{pass:?} {variant:?}"))
        .specialized(&variant.constants())
        .targets(colors, ds, samples);
    Pipeline::new(ctx, layout, &desc)
}

/// `desc`, or in a reflected view `desc` where the mirror bit is set.
pub(super) fn where_drawn(desc: PipelineDesc, in_mirror: bool) -> PipelineDesc {
    match in_mirror {
        true => desc.in_mirror(),
        false => desc,
    }
}

/// The shaders of a forward step that draws the scene: Phong (and mixed) variants evaluate
/// per pixel (`fragment[0]`, or `[1]` when a flat or Gouraud surface fetches its triangle);
/// a flat or Gouraud variant evaluates its terms per vertex (gouraud.vert) or per triangle
/// (flat.geom) and the fragment stage multiplies by visibility (`[2]`).
///
/// A geometry stage moves llvmpipe's vertex pipeline off the path the depth step takes, and
/// the depth it rasterises is no longer bit-equal to that step's (measured: depth EQUAL then
/// fails on whole triangles at 4 samples), so flat uses it only in the one-pass frame,
/// whose own depth test is LESS; steps that test EQUAL evaluate flat per pixel.
fn forward_shaders(
    desc: PipelineDesc,
    variant: Variant,
    fragment: [&'static [u8]; 3],
) -> PipelineDesc {
    let equal = desc.tests_depth_equal();
    match variant.per_vertex() {
        Some(Shading::Gouraud) => desc.shaders(shaders::GOURAUD_VERT, Some(fragment[2])),
        Some(Shading::Flat) if !equal => desc
            .shaders(shaders::SCENE_VERT, Some(fragment[2]))
            .geometry(shaders::FLAT_GEOM),
        // A textured surface finds its texture coordinates through its triangle too.
        _ if variant.textured => desc.shaders(shaders::SCENE_VERT, Some(fragment[1])),
        _ => desc.shaders(
            shaders::SCENE_VERT,
            Some(shaders::for_shadings(
                variant.shadings,
                fragment[0],
                fragment[1],
            )),
        ),
    }
}
