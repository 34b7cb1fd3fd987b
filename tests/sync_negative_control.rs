//! The negative control of synchronisation validation: frames recorded with one barrier's
//! synchronisation stripped on purpose (its layout transition kept, so core validation is
//! satisfied) should be reported, or the frames-in-flight test could pass because the layer
//! saw nothing. Each case is its own renderer and device, one after the other (the
//! fault is process-wide, so this binary holds only this test). The fault exists only in
//! builds with the `fault-injection` feature, which the README's test command turns on.
#![cfg(feature = "fault-injection")]

mod common;

use common::scenes::{shadow_stage, stage_light};
use senka::render::{RenderOptions, Renderer};
use senka::scene::ShadowTechnique;
use senka::vk::{strip_barriers_for_negative_control, ImageUse};

#[test]
fn frames_missing_a_barrier_are_reported() {
    let mut s = shadow_stage(64, false);
    let mut map = stage_light("point", ShadowTechnique::Map);
    map.shadow_map_size = 128;
    s.lights.push(map);
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    let cases = [
        // Shadow-map layers written as depth attachments, then sampled by lighting.
        (ImageUse::DepthAttachment, ImageUse::FragmentRead, true),
        // The G-buffer written by the depth step, then fetched by deferred lighting.
        (ImageUse::ColorAttachment, ImageUse::FragmentRead, true),
        // The depth-stencil written by the stencil step, then tested by the light's own
        // lighting step: attachment to attachment across two dynamic renderings. The
        // 1.3.239 layer does not track this hazard (README "Validation"): recorded, not
        // asserted; the frames-in-flight test's pixel comparison stands in for it.
        (
            ImageUse::DepthStencilAttachment,
            ImageUse::DepthStencilAttachment,
            false,
        ),
    ];
    let mut report = vec![];
    for (from, to, reported) in cases {
        let ctx = common::validating_context();
        let mut r = Renderer::new(&ctx).expect("renderer");
        strip_barriers_for_negative_control(Some((from, to)));
        let rendered = r.render(&s, &RenderOptions::default());
        let rendered2 = r.render(&s, &RenderOptions::default());
        strip_barriers_for_negative_control(None);
        rendered.and(rendered2).expect("the frames still render");
        let messages = ctx.take_validation_messages();
        println!(
            "without the barrier {from:?} -> {to:?}: {} message(s){}",
            messages.len(),
            messages
                .first()
                .map(|m| format!(", e.g. {}", &m[..m.len().min(300)]))
                .unwrap_or_default()
        );
        let hazards = messages
            .iter()
            .filter(|m| m.contains("SYNC-HAZARD"))
            .count();
        report.push((from, to, reported, hazards));
    }
    for (from, to, reported, hazards) in &report {
        if *reported {
            assert!(
                *hazards > 0,
                "a barrier {from:?} -> {to:?} without synchronisation must be reported as a hazard"
            );
        }
    }
}
