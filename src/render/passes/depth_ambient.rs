//! The depth step: the opaque scene's depth (LESS, written) seen from a view, with what
//! every surface shows lit or shadowed, emissive + I_a k_a (L3), into the HDR target; with
//! a G-buffer also each pixel's surface (position, normal, object, primitive, plane) for
//! the deferred lighting steps. Clears depth and stencil (count 0 everywhere). A mirror's
//! reflected view keeps them instead (its pipelines draw where the mirror bit is set, over
//! the depth `mirror::mark` reset) and writes the reflection target.

use super::{draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, DrawGroup, FrontFace, Push};
use crate::render::resources::GBuffer;
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

/// What the depth step writes besides depth and stencil.
pub struct Outputs<'a> {
    pub hdr: &'a Image,
    pub depth: &'a Image,
    pub gbuffer: Option<&'a GBuffer>,
    /// The HDR target's clear value: the background's linear intensity.
    pub background: [f32; 4],
    /// A reflected view: depth and stencil kept.
    pub in_mirror: bool,
}

#[allow(clippy::too_many_arguments)]
pub fn record<'p>(
    cmd: &Cmd,
    records: &DrawRecords,
    pipeline_of: &dyn Fn(&DrawGroup) -> &'p Pipeline,
    geometry: Geometry,
    draws: &'p [Draw],
    view: u32,
    view_front: FrontFace,
    out: &Outputs,
) {
    let mut colors = vec![Attachment::new(out.hdr, Load::Color(out.background))];
    if let Some(g) = out.gbuffer {
        // Background pixels keep zeros and are never read (deferred steps test depth).
        for image in g.images() {
            colors.push(Attachment::new(image, Load::Uint([0; 4])));
        }
    }
    for a in &colors {
        cmd.use_image(a.image, ImageUse::ColorAttachment, Contents::Discard);
    }
    let (contents, load) = match out.in_mirror {
        true => (Contents::Keep, Load::Keep),
        false => (
            Contents::Discard,
            Load::DepthStencil {
                depth: 1.0,
                stencil: 0,
            },
        ),
    };
    cmd.use_image(out.depth, ImageUse::DepthStencilAttachment, contents);
    let depth = Attachment::new(out.depth, load);
    cmd.begin_rendering(&Rendering {
        colors: &colors,
        depth: Some(depth),
        size: None,
    });
    draw_objects(
        cmd,
        records,
        view,
        geometry,
        draws.iter(),
        pipeline_of,
        Push::default(),
        view_front,
        Culling::BackFaces,
    );
    cmd.end_rendering();
}
