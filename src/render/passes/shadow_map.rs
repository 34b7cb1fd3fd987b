//! D2 pass 1: the scene's casters rendered into one shadow-map layer from its light.
//! Depth only, depth clamp on (casters nearer than the light's near plane still write),
//! slope-scaled bias (the pipeline's), no culling: every caster triangle blocks light
//! whichever side faces the light. Each caster reads its object by instance
//! (shadow_depth.vert): one draw each, set 3 bound once for the layer's view.

use super::{DrawRecords, Geometry};
use crate::plan::{Draw, Push, ShadowLayerJob};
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
    cmd.bind_vertex_buffer(geometry.vertices);
    cmd.bind_index_buffer(geometry.indices);
    cmd.bind_pipeline(pipeline);
    cmd.push(pipeline, &Push::default());
    // The object's record is not read: the view's is.
    records.bind(cmd, 0, job.view);
    // No culling; the winding is irrelevant without a fragment stage.
    cmd.set_faces(true, false);
    for d in draws.iter().filter(|d| d.casts_shadows) {
        // SAFETY: as draw_objects' draws: the packet's ranges of the bound scene buffers,
        // and instance `d.object` indexes the frame's objects, which its storage buffer
        // holds in every frame that draws a shadow map (submit.rs).
        unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
    }
    cmd.end_rendering();
}
