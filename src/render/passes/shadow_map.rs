//! D2 pass 1: the scene's casters rendered into one shadow-map layer from its light.
//! Depth only, depth clamp on (casters nearer than the light's near plane still write),
//! slope-scaled bias (the pipeline's), no culling: every caster triangle blocks light
//! whichever side faces the light.

use super::{draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, FrontFace, Push, ShadowLayerJob};
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

/// Renders `job`'s layer of `atlas`; the frame's `first` layer discards what the atlas held
/// (every layer is cleared and redrawn each frame).
#[allow(clippy::too_many_arguments)]
pub fn record(
    cmd: &Cmd,
    records: &DrawRecords,
    pipeline: &Pipeline,
    geometry: Geometry,
    draws: &[Draw],
    atlas: &Image,
    layer: u32,
    job: &ShadowLayerJob,
    first: bool,
) {
    let contents = if first {
        Contents::Discard
    } else {
        Contents::Keep
    };
    cmd.use_image(atlas, ImageUse::DepthAttachment, contents);
    let depth = Attachment::new(
        atlas,
        Load::DepthStencil {
            depth: 1.0,
            stencil: 0,
        },
    )
    .layer(layer);
    cmd.begin_rendering(&Rendering {
        colors: &[],
        depth: Some(depth),
        size: Some((job.size, job.size)),
    });
    draw_objects(
        cmd,
        records,
        job.view,
        geometry,
        draws.iter().filter(|d| d.casts_shadows),
        &|_| pipeline,
        Push::default(),
        FrontFace::CounterClockwise,
        Culling::None,
    );
    cmd.end_rendering();
}
