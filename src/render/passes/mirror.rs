//! L1: a planar mirror, through the stencil's mirror bit (`plan/mirror.rs` builds its
//! reflected view).
//! 1. [`mark`], once the camera's view is lit: the mirror drawn with depth EQUAL sets the
//!    bit on its visible pixels (`PipelineDesc::stencil_mark_mirror`), and a full-screen
//!    triangle puts their depth back at the far plane (`reset_depth_in_mirror`);
//! 2. the reflected view's own steps (depth, stencil writers, lighting, darkening) draw
//!    into the reflection target where the bit is set (`PipelineDesc::in_mirror`);
//! 3. [`composite`]: ks times the reflection added onto the mirror's own lit value where
//!    the bit is set, and the bit cleared for the next mirror; when transparent surfaces
//!    follow, the mirror's depth is first restored there, for them to be tested against.
//!
//! The camera's depth outside the mirror is never written by a reflected view, so every
//! mirror marks its pixels against the same depth, however many came before.

use super::{begin_over_scene, draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, FrontFace, Push, CAMERA_VIEW};
use crate::render::pipelines::MirrorFixed;
use crate::vk::{Cmd, Contents, Image, ImageUse, Pipeline};

/// Marks `mirror`'s visible pixels and resets their depth.
pub fn mark(
    cmd: &Cmd,
    records: &DrawRecords,
    pipelines: &MirrorFixed,
    mirror: &Draw,
    geometry: Geometry,
    hdr: &Image,
    depth: &Image,
) {
    begin_over_scene(cmd, hdr, depth);
    // With the culling the depth step drew it with, so exactly its visible pixels pass EQUAL.
    draw_mirror(cmd, records, mirror, geometry, &pipelines.mark);
    cmd.bind_pipeline(&pipelines.reset_depth);
    cmd.push(&pipelines.reset_depth, &Push::default());
    cmd.set_faces(true, false);
    cmd.draw(3);
    cmd.end_rendering();
}

/// Adds ks (the mirror's material, read through its draw record) times `reflection` onto
/// `hdr` where the mirror bit is set, clearing the bit. With `restore_depth` (the camera's
/// transparent surfaces are drawn later, T4) the mirror's own depth is first written back
/// there over the reflected scene's.
#[allow(clippy::too_many_arguments)]
pub fn composite(
    cmd: &Cmd,
    records: &DrawRecords,
    pipelines: &MirrorFixed,
    mirror: &Draw,
    geometry: Geometry,
    restore_depth: bool,
    reflection: &Image,
    hdr: &Image,
    depth: &Image,
) {
    cmd.use_image(reflection, ImageUse::FragmentRead, Contents::Keep);
    begin_over_scene(cmd, hdr, depth);
    if restore_depth {
        draw_mirror(cmd, records, mirror, geometry, &pipelines.restore_depth);
    }
    cmd.bind_pipeline(&pipelines.composite);
    cmd.push(&pipelines.composite, &Push::default());
    records.bind(cmd, mirror.object, CAMERA_VIEW);
    cmd.set_faces(true, false);
    cmd.draw(3);
    cmd.end_rendering();
}

/// The mirror drawn from the camera with `pipeline`, culled as its depth step drew it, so
/// exactly its visible pixels pass an EQUAL test and an ALWAYS write gives back its depth.
fn draw_mirror(
    cmd: &Cmd,
    records: &DrawRecords,
    mirror: &Draw,
    geometry: Geometry,
    pipeline: &Pipeline,
) {
    draw_objects(
        cmd,
        records,
        CAMERA_VIEW,
        geometry,
        std::iter::once(mirror),
        &|_| pipeline,
        Push::default(),
        FrontFace::CounterClockwise,
        Culling::BackFaces,
    );
}
