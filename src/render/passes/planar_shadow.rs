//! D1: one planar light's projective shadows into the stencil's count bits.
//!
//! Over the depth the depth step wrote: zero the count bits unless the step starts from the
//! depth step's clear (the masked full-screen draw of the volume step), then per receiver
//! (a plane with `receives_planar_shadows`):
//! 1. mark: the receiver drawn with depth EQUAL sets the planar bit on the pixels where it
//!    is the visible surface (`PipelineDesc::stencil_planar_receiver`);
//! 2. shadow: every other caster drawn through the receiver's planar-shadow view (the
//!    camera times D1's `M`, planar.vert clipping what lies below the plane or beyond the
//!    light) sets the count to 1 where the bit is set, with no depth test
//!    (`PipelineDesc::stencil_planar_shadow`): the lecture's stencil clip, counted once
//!    however many casters overlap, and no z-fighting since nothing is depth-tested;
//! 3. unmark: the receiver again clears its bit, so the next receiver's casters land on
//!    its own pixels only and the next planar light starts from clear bits.
//!
//! The light's lighting step follows with count EQUAL 0 (`lighting.rs`): shadowed receiver
//! pixels are skipped, every other surface (count 0) is lit, as the reference does. In the
//! `darken` style the light was added everywhere before, and [`darken`] follows instead:
//! the lecture's darkened projection, the HDR target times planar_darken where counted.

use super::{begin_over_scene, clear_counts, draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, FrontFace, PlanarLightDraws, Push};
use crate::render::pipelines::Fixed;
use crate::vk::{Cmd, Image, Pipeline};

/// The planar step's inputs: the light's receivers, the scene's draws and where their
/// meshes are.
pub struct Planar<'a> {
    pub light: &'a PlanarLightDraws,
    /// The light's index among the frame's lights.
    pub gpu_light: u32,
    /// What the view draws (the receivers it can mark).
    pub draws: &'a [Draw],
    /// Every caster of the world, also those a reflected view leaves out (its mirror).
    pub casters: &'a [Draw],
    /// Which scene view this is (`FramePacket::scene_view_ordinal`): the receivers'
    /// flattened views for it.
    pub ordinal: usize,
    pub geometry: Geometry<'a>,
    /// The flattened casters' pipeline (`Fixed::planar_shadow` unless the scene turns the
    /// clip or the lift off).
    pub shadow: &'a Pipeline,
}

/// Leaves the count bits 1 on the receivers' pixels in the light's planar shadow, 0
/// elsewhere, and the planar bit clear everywhere.
#[allow(clippy::too_many_arguments)]
pub fn record(
    cmd: &Cmd,
    records: &DrawRecords,
    pipelines: &Fixed,
    planar: &Planar,
    view: u32,
    view_front: FrontFace,
    hdr: &Image,
    depth: &Image,
    clear_first: bool,
) {
    begin_over_scene(cmd, hdr, depth);
    if clear_first {
        clear_counts(cmd, pipelines);
    }
    let push = Push {
        first_light: planar.gpu_light,
        light_count: 1,
        ..Push::default()
    };
    // The receiver, marked and unmarked with the culling the depth step drew it with, so
    // exactly its visible pixels pass depth EQUAL.
    let receiver_with = |receiver: &Draw, pipeline: &Pipeline| {
        draw_objects(
            cmd,
            records,
            view,
            planar.geometry,
            std::iter::once(receiver),
            &|_| pipeline,
            push,
            view_front,
            Culling::BackFaces,
        )
    };
    for r in &planar.light.receivers {
        let Some(receiver) = planar.draws.iter().find(|d| d.object == r.object) else {
            continue;
        };
        receiver_with(receiver, &pipelines.planar_mark);
        // Flattened, a triangle may face either way: cull none.
        draw_objects(
            cmd,
            records,
            r.view(planar.ordinal),
            planar.geometry,
            planar
                .casters
                .iter()
                .filter(|d| d.casts_shadows && d.object != r.object),
            &|_| planar.shadow,
            push,
            view_front,
            Culling::None,
        );
        receiver_with(receiver, &pipelines.planar_unmark);
    }
    cmd.end_rendering();
}

/// D1 darken: multiplies the HDR target by planar_darken (darken.frag, `Blend::Multiply`)
/// where the count bits are not 0, sample by sample: the shadow the step before counted.
/// In a reflected view it darkens the whole reflection target: a stencil test cannot ask
/// for "count not 0 and mirror set" at once, and only the mirror's pixels are composited.
pub fn darken(cmd: &Cmd, records: &DrawRecords, pipeline: &Pipeline, hdr: &Image, depth: &Image) {
    begin_over_scene(cmd, hdr, depth);
    records.bind(cmd, 0, crate::plan::CAMERA_VIEW);
    cmd.bind_pipeline(pipeline);
    cmd.push(pipeline, &Push::default());
    cmd.set_faces(true, false);
    cmd.draw(3);
    cmd.end_rendering();
}
