//! A submission that fails (a fault injected after its recording, as a `vkQueueSubmit2`
//! error would) moves no image's tracked use: every target and the atlas still claim the
//! layout the last successful frame left them in, and the next frame, whose barriers start
//! from those, is validation-clean (synchronisation validation on) and draws the same
//! image. The failed frame is a `--debug stencil` one, which leaves the depth-stencil in
//! another layout than a lit frame does (copied from): were the uses moved at record time,
//! the tracked ones would differ and the next frame's first barriers would name a layout
//! the device never reached. Its own binary: the fault is process-wide.
#![cfg(feature = "fault-injection")]

mod common;

use common::scenes::{shadow_stage, stage_light};
use senka::render::{DebugView, RenderOptions, Renderer};
use senka::scene::ShadowTechnique;
use senka::vk::fail_next_submission;

#[test]
fn a_failed_submission_leaves_every_tracked_layout_and_the_next_frame_is_clean() {
    // A pcf spot light's map, a volume light and a G-buffer: every kind of target in use.
    let mut s = shadow_stage(64, false);
    s.lights.extend([
        stage_light("spot", ShadowTechnique::Pcf),
        stage_light("directional", ShadowTechnique::Volume),
    ]);
    let ctx = common::validating_context();
    let mut r = Renderer::new(&ctx).expect("renderer");
    let options = RenderOptions::default();
    let first = r.render(&s, &options).expect("the first frame");
    let before = r.tracked_uses();
    assert!(before.len() >= 4, "{before:?}");
    // The stencil view of the volume light: its last step copies the counts out.
    let stencil = RenderOptions {
        debug: Some(DebugView::Stencil),
        debug_light: 1,
        ..RenderOptions::default()
    };
    fail_next_submission();
    let failed = r.render(&s, &stencil);
    assert!(failed.is_err(), "the injected fault fails the frame");
    assert_eq!(
        r.tracked_uses(),
        before,
        "a failed submission moved tracked layouts"
    );
    let next = r.render(&s, &options).expect("the frame after the failure");
    common::assert_no_messages(
        ctx.take_validation_messages(),
        "frames around a failed submission",
    );
    assert_eq!(next.pixels, first.pixels, "the frame after the failure");
    // The control: the same stencil frame, submitted, does move the depth-stencil's use.
    r.render(&s, &stencil).expect("the stencil frame");
    assert_ne!(
        r.tracked_uses(),
        before,
        "the stencil frame leaves other layouts"
    );
    common::assert_no_messages(ctx.take_validation_messages(), "the stencil frame");
}
