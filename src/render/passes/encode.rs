//! The HDR target into exact 8-bit codes: resolved (the samples' linear values averaged at
//! msaa 4), tone-mapped and encoded (encode.frag, encode_ms.frag). In a fused deferred
//! frame the step also adds the lights that need no stencil, from the G-buffer, before encoding
//! (deferred_encode.frag): one full-screen pass instead of two, tested GREATER against the
//! scene's depth so only covered pixels are shaded; the rest keep the background's code
//! the target was cleared to.

use super::DrawRecords;
use crate::plan::{LightSet, Push};
use crate::render::resources::GBuffer;
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Pipeline, Rendering};

/// A deferred frame's last step: its plain lights, the G-buffer and the depth to test.
pub struct DeferredLights<'a> {
    pub lights: &'a LightSet,
    pub gbuffer: &'a GBuffer,
    pub depth: &'a Image,
    pub atlas: &'a Image,
    pub background_code: [u32; 4],
}

pub fn record(
    cmd: &Cmd,
    records: &DrawRecords,
    pipeline: &Pipeline,
    hdr: &Image,
    encoded: &Image,
    view: u32,
    deferred: Option<DeferredLights>,
) {
    cmd.use_image(hdr, ImageUse::FragmentRead, Contents::Keep);
    cmd.use_image(encoded, ImageUse::ColorAttachment, Contents::Discard);
    let mut push = Push::default();
    match &deferred {
        Some(d) => {
            for g in d.gbuffer.images().into_iter().chain([d.atlas]) {
                cmd.use_image(g, ImageUse::FragmentRead, Contents::Keep);
            }
            cmd.use_image(d.depth, ImageUse::DepthStencilAttachment, Contents::Keep);
            cmd.begin_rendering(&Rendering {
                colors: &[Attachment::new(encoded, Load::Uint(d.background_code))],
                depth: Some(Attachment::new(d.depth, Load::Keep).discard_after()),
                size: None,
            });
            push.first_light = d.lights.first;
            push.light_count = d.lights.count;
        }
        // Every pixel is written: nothing to clear.
        None => cmd.begin_rendering(&Rendering {
            colors: &[Attachment::new(encoded, Load::Keep)],
            depth: None,
            size: None,
        }),
    }
    records.bind(cmd, 0, view);
    cmd.bind_pipeline(pipeline);
    cmd.push(pipeline, &push);
    cmd.set_faces(true, false);
    cmd.draw(3);
    cmd.end_rendering();
}
