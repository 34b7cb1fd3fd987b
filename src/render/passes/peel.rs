//! T4 `transparency_order = "exact"`: depth peeling from the farthest layer to the
//! nearest, so every pixel composites its transparent fragments in their true order even
//! where surfaces intersect (which no sort of whole objects or triangles can order).
//! Per layer, with the scene's depth as the bound (the opaque surface at first):
//! 1. every transparent fragment nearer than the scene's depth writes its depth into the
//!    peel layer, cleared to 0, through a MAX blend: the layer's (farthest) depth;
//! 2. a full-screen pass writes the peel layer into the scene's depth (0 where the layer
//!    is empty, so nothing nearer remains there);
//! 3. the transparent surfaces drawn again with depth EQUAL are exactly the layer's
//!    fragments: each is lit and blended (T2/T3) over the layers behind it.
//!
//! Fragments at the same depth in one pixel are one layer, blended in draw order, which
//! the API fixes: the result is the same on every run. After the plan's layer count, what
//! is still nearer is composited in the sorted order (`transparency.rs`). The scene's depth
//! ends as the nearest layer's: nothing after this step reads it but a mirror's composite,
//! which restores the mirror's own first.

use super::transparency::{self, Target, Transparent};
use super::DrawRecords;
use crate::plan::Push;
use crate::render::pipelines::PeelFixed;
use crate::vk::{Attachment, Cmd, Contents, Image, ImageUse, Load, Rendering};

/// Peels `layers` layers of `t`'s draws over `target`, then composites the rest.
pub fn record<'p>(
    cmd: &Cmd,
    records: &DrawRecords,
    t: &Transparent<'p>,
    target: &Target,
    pipelines: &'p PeelFixed,
    peel: &Image,
    layers: u32,
) {
    for _ in 0..layers {
        // 1. The layer's depth.
        cmd.use_image(peel, ImageUse::ColorAttachment, Contents::Discard);
        cmd.use_image(
            target.depth,
            ImageUse::DepthStencilAttachment,
            Contents::Keep,
        );
        cmd.begin_rendering(&Rendering {
            colors: &[Attachment::new(peel, Load::Color([0.0; 4]))],
            depth: Some(Attachment::new(target.depth, Load::Keep)),
            size: None,
        });
        transparency::draw(cmd, records, t, &|_| &pipelines.depth, false);
        cmd.end_rendering();
        // 2. The layer's depth as the scene's.
        cmd.use_image(peel, ImageUse::FragmentRead, Contents::Keep);
        cmd.begin_rendering(&Rendering {
            colors: &[],
            depth: Some(Attachment::new(target.depth, Load::Keep)),
            size: None,
        });
        cmd.bind_pipeline(&pipelines.store);
        cmd.push(&pipelines.store, &Push::default());
        records.bind(cmd, 0, t.view);
        cmd.set_faces(true, false);
        cmd.draw(3);
        cmd.end_rendering();
        // 3. The layer's fragments, lit and blended.
        transparency::begin(cmd, target);
        transparency::draw(cmd, records, t, &|d| (t.pipeline_of)(d, true), true);
        cmd.end_rendering();
    }
    // What lies nearer than the last layer, in sorted order.
    transparency::record(cmd, records, t, target);
}
