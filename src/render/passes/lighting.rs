//! The additive lighting steps (L9 summed over lights), into the HDR target with blending
//! ONE + ONE. Forward (multisampled frames): the scene drawn again with depth EQUAL, one
//! specialised pipeline per (BRDF, shading) group. Deferred: one full-screen triangle
//! tested GREATER against the scene's depth, reading each pixel's surface from the G-buffer.
//! A stencilled step (a volume light's own) is drawn only where the count bits are 0,
//! within the light's screen bounds when it has a range.

use super::{draw_objects, Culling, DrawRecords, Geometry};
use crate::plan::{Draw, DrawGroup, FrontFace, LightSet, Push};
use crate::render::resources::GBuffer;
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

/// Where a lighting step finds its surfaces, with what it needs for them.
pub enum Surfaces<'f, 'p> {
    /// The scene again: its draws, the pipeline of each, its meshes.
    Forward {
        draws: &'p [Draw],
        pipeline_of: &'f dyn Fn(&DrawGroup) -> &'p Pipeline,
        geometry: Geometry<'p>,
    },
    /// The G-buffer, with the step's one full-screen pipeline.
    Deferred {
        gbuffer: &'p GBuffer,
        pipeline: &'p Pipeline,
    },
}

/// The HDR target it adds into, the scene's depth-stencil it tests against, the shadow
/// atlas its shadow-mapped lights read.
pub struct Target<'a> {
    pub hdr: &'a Image,
    pub depth: &'a Image,
    pub atlas: &'a Image,
    pub scissor: Option<[u32; 4]>,
}

pub fn record(
    cmd: &Cmd,
    records: &DrawRecords,
    surfaces: Surfaces,
    lights: &LightSet,
    view: u32,
    view_front: FrontFace,
    target: &Target,
) {
    if let Surfaces::Deferred { gbuffer, .. } = &surfaces {
        for g in gbuffer.images() {
            cmd.use_image(g, ImageUse::FragmentRead, Contents::Keep);
        }
    }
    cmd.use_image(target.atlas, ImageUse::FragmentRead, Contents::Keep);
    cmd.use_image(target.hdr, ImageUse::ColorAttachment, Contents::Keep);
    cmd.use_image(
        target.depth,
        ImageUse::DepthStencilAttachment,
        Contents::Keep,
    );
    cmd.begin_rendering(&Rendering {
        colors: &[Attachment::new(target.hdr, Load::Keep)],
        depth: Some(Attachment::new(target.depth, Load::Keep)),
        size: None,
    });
    if let Some(scissor) = target.scissor {
        cmd.set_scissor(scissor);
    }
    let push = Push {
        first_light: lights.first,
        light_count: lights.count,
        ..Push::default()
    };
    match surfaces {
        Surfaces::Forward {
            draws,
            pipeline_of,
            geometry,
        } => draw_objects(
            cmd,
            records,
            view,
            geometry,
            draws.iter(),
            pipeline_of,
            push,
            view_front,
            Culling::BackFaces,
        ),
        Surfaces::Deferred { pipeline, .. } => {
            records.bind(cmd, 0, view);
            cmd.bind_pipeline(pipeline);
            cmd.push(pipeline, &push);
            cmd.set_faces(true, false);
            cmd.draw(3);
        }
    }
    cmd.end_rendering();
}
