//! A whole frame in one pass, where no light needs the stencil and there is one sample:
//! depth test LESS and written, the ambient term plus every light of the step, tone-mapped
//! and encoded into the 8-bit target (forward_encoded.frag). The target is cleared to the
//! background's code first, so pixels no surface covers need no shading at all.

use super::{draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, DrawGroup, FrontFace, LightSet, Push};
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

#[allow(clippy::too_many_arguments)]
pub fn record<'p>(
    cmd: &Cmd,
    records: &DrawRecords,
    pipeline_of: &dyn Fn(&DrawGroup) -> &'p Pipeline,
    geometry: Geometry,
    draws: &'p [Draw],
    view: u32,
    view_front: FrontFace,
    lights: Option<&LightSet>,
    encoded: &Image,
    depth: &Image,
    atlas: &Image,
    background_code: [u32; 4],
) {
    cmd.use_image(atlas, ImageUse::FragmentRead, Contents::Keep);
    cmd.use_image(encoded, ImageUse::ColorAttachment, Contents::Discard);
    cmd.use_image(depth, ImageUse::DepthStencilAttachment, Contents::Discard);
    let depth = Attachment::new(
        depth,
        Load::DepthStencil {
            depth: 1.0,
            stencil: 0,
        },
    )
    .discard_after();
    cmd.begin_rendering(&Rendering {
        colors: &[Attachment::new(encoded, Load::Uint(background_code))],
        depth: Some(depth),
        size: None,
    });
    let push = Push {
        first_light: lights.map_or(0, |s| s.first),
        light_count: lights.map_or(0, |s| s.count),
        ..Push::default()
    };
    draw_objects(
        cmd,
        records,
        view,
        geometry,
        draws.iter(),
        pipeline_of,
        push,
        view_front,
        Culling::BackFaces,
    );
    cmd.end_rendering();
}
