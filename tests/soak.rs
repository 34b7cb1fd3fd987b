//! Reliability over many frames and at teardown, with the validation layer (and its
//! synchronisation validation) on; any message fails a test:
//! - soak: 2,000 frames of a shadowed scene whose lights move every frame, two in flight;
//!   the live Vulkan objects and allocated bytes after the warm-up equal those at the end;
//! - teardown: a renderer that drew every kind of frame leaves, once dropped, exactly what
//!   a bare context holds, and destroying the device makes the layer report no object
//!   alive; a negative control leaks one buffer on purpose and shows both checks catch it;
//! - determinism: a scene rendered twice gives the same bytes, and the last of 60 moving
//!   frames in flight equals a fresh single render of its state.

use crate::common;

use common::assert_no_messages;
use common::scenes::{moving_stage, moving_stage_at, shadow_stage, stage_light};
use senka::plan::StepKind;
use senka::render::{RenderOptions, RenderOutput, Renderer};
use senka::scene::{Scene, ShadowTechnique};
use senka::vk::{Buffer, BufferDesc, Context, Live, ValidationLog};
use std::collections::VecDeque;
use std::time::Instant;

/// The soak's frame count, and the warm-up after which nothing may be created for good.
const SOAK_FRAMES: usize = 2000;
/// One whole period of the lights' motion ([`PERIOD`]): every state the soak draws later
/// was drawn once before this, so a buffer grown for a larger frame is grown by then and
/// anything that still accumulates afterwards is a leak.
const WARMUP: usize = 50;
const PERIOD: usize = 50;
const SIZE: u32 = 64;

/// A context of its own with validation and synchronisation validation on, and a handle on
/// its messages that outlives it.
fn context() -> (Context, ValidationLog) {
    let ctx = common::validating_context();
    let log = ctx.validation_log().expect("validation is on");
    (ctx, log)
}

/// The moving stage at `size` pixels. At 64x64 its 4.6k triangles make it a G-buffer
/// frame (config.rs, DEFERRED_MIN_TRIANGLES_PER_PIXEL).
fn moving_scene(size: u32) -> Scene {
    moving_stage(size, 128)
}

/// Frame `i`'s state, back where it started every [`PERIOD`] frames.
fn at_frame(base: &Scene, i: usize) -> Scene {
    moving_stage_at(base, i, PERIOD)
}

/// Submits frames `range` of `base` two in flight, reading each back, and returns the
/// output of the last one.
fn run_frames(
    r: &mut Renderer,
    prepared: &mut senka::render::PreparedScene,
    base: &Scene,
    range: std::ops::Range<usize>,
) -> RenderOutput {
    let options = RenderOptions::default();
    let mut pending = VecDeque::new();
    let mut last = None;
    for i in range {
        let ticket = r
            .submit(prepared, &at_frame(base, i), &options, true)
            .unwrap_or_else(|e| panic!("frame {i}: {e}"));
        pending.push_back(ticket);
        // Two frames in flight: collect the older one only once the next is submitted.
        if pending.len() > 2 {
            r.finish(pending.pop_front().unwrap()).expect("finish");
        }
    }
    while let Some(t) = pending.pop_front() {
        last = Some(r.finish(t).expect("finish"));
    }
    last.expect("at least one frame")
}

#[test]
fn two_thousand_moving_frames_leave_no_object_or_byte_behind() {
    let (ctx, log) = context();
    let mut r = Renderer::new(&ctx).expect("renderer");
    let base = moving_scene(SIZE);
    let mut prepared = r.prepare(&base).expect("prepare");
    let started = Instant::now();
    run_frames(&mut r, &mut prepared, &base, 0..WARMUP);
    r.wait_idle().expect("idle");
    let warm = ctx.live();
    let warm_s = started.elapsed().as_secs_f64();
    run_frames(&mut r, &mut prepared, &base, WARMUP..SOAK_FRAMES);
    r.wait_idle().expect("idle");
    let end = ctx.live();
    let total_s = started.elapsed().as_secs_f64();
    let soaked = (SOAK_FRAMES - WARMUP) as f64;
    println!(
        "soak: {SOAK_FRAMES} frames of {SIZE}x{SIZE} (2 lights: PCF + volume, 2 in flight) in {total_s:.1} s, {:.0} frames/s after the warm-up",
        soaked / (total_s - warm_s)
    );
    println!("live after frame {WARMUP}: {warm}");
    println!("live after frame {SOAK_FRAMES}: {end}");
    println!("counters: {:?}", r.counters());
    assert_no_messages(log.take(), "soak");
    assert_eq!(
        warm, end,
        "objects or device memory accumulated between frame {WARMUP} and frame {SOAK_FRAMES}"
    );
    let c = r.counters();
    assert_eq!(c.frames, SOAK_FRAMES as u64);
    assert_eq!(
        (c.scene_uploads, c.target_builds, c.atlas_builds),
        (1, 1, 1)
    );
}

/// Whether a frame ran a depth step, with a G-buffer or without (`None`: either).
fn ran_depth_step(out: &RenderOutput, gbuffer: Option<bool>) -> bool {
    out.stats.ran(|k| match k {
        StepKind::DepthAmbient { gbuffer: g } => gbuffer.is_none_or(|want| want == g),
        _ => false,
    })
}

#[test]
fn a_dropped_renderer_leaves_what_a_bare_context_holds_and_the_device_reports_no_leak() {
    let (ctx, log) = context();
    let bare = ctx.live();
    println!("bare context: {bare}");
    let mut r = Renderer::new(&ctx).expect("renderer");
    let options = RenderOptions::default();
    // Shadow map + volume on a heavy frame: G-buffer lighting.
    let deferred = r.render(&moving_scene(SIZE), &options).expect("render");
    assert!(ran_depth_step(&deferred, Some(true)), "a G-buffer frame");
    // Shadow maps only: one forward pass.
    let mut maps = moving_scene(SIZE);
    maps.lights.truncate(1);
    let forward = r.render(&maps, &options).expect("render");
    assert!(!ran_depth_step(&forward, None), "a one-pass forward frame");
    // A volume light on a light scene (few triangles per pixel): stencilled forward steps.
    let mut light = shadow_stage(224, false);
    light
        .lights
        .push(stage_light("point", ShadowTechnique::Volume));
    let stencilled = r.render(&light, &options).expect("render");
    assert!(
        ran_depth_step(&stencilled, Some(false)) && !ran_depth_step(&stencilled, Some(true)),
        "a stencilled forward frame: {:?}",
        stencilled.stats.steps
    );
    // Four samples, then a resize.
    let mut msaa = moving_scene(SIZE);
    msaa.render.msaa = 4;
    r.render(&msaa, &options).expect("render");
    let mut resized = moving_scene(SIZE);
    resized.render.width = 80;
    resized.render.height = 48;
    r.render(&resized, &options).expect("render");
    let used = ctx.live();
    println!("renderer after its frames: {used}");
    assert!(used.objects > bare.objects);
    drop(r);
    let after = ctx.live();
    println!("after dropping the renderer: {after}");
    assert_no_messages(log.take(), "rendering");
    // gpu-allocator keeps an emptied memory block for reuse (`reserved_bytes`); it goes
    // with the device. What must be back to bare is every object and every allocation.
    let held = |l: &Live| (l.objects, l.allocated_bytes, l.kinds.clone());
    assert_eq!(
        held(&after),
        held(&bare),
        "the dropped renderer left objects or memory"
    );
    ctx.destroy()
        .unwrap_or_else(|_| panic!("the context is still held: the device was not destroyed"));
    assert_no_messages(log.take(), "vkDestroyDevice (objects never destroyed)");
}

#[test]
fn negative_control_a_leaked_buffer_is_caught_by_both_checks() {
    let (ctx, log) = context();
    let bare = ctx.live();
    Buffer::new(&ctx, BufferDesc::storage(256), "leaked on purpose")
        .expect("buffer")
        .leak_for_negative_control();
    let after = ctx.live();
    println!("bare: {bare}\nafter the leak: {after}");
    assert_eq!(
        after.objects,
        bare.objects + 1,
        "live() counts the leaked buffer"
    );
    assert_no_messages(log.take(), "before the teardown");
    ctx.destroy()
        .unwrap_or_else(|_| panic!("the context is still held: the device was not destroyed"));
    let messages = log.take();
    println!("the layer at vkDestroyDevice:\n{}", messages.join("\n"));
    assert!(
        messages
            .iter()
            .any(|m| m.contains("VkBuffer") && m.contains("leaked on purpose")),
        "the validation layer reports the leaked buffer when the device is destroyed: {messages:?}"
    );
}

#[test]
fn a_scene_renders_to_the_same_bytes_twice_in_one_process() {
    let (ctx, log) = context();
    let scene = at_frame(&moving_scene(SIZE), 7);
    let mut r = Renderer::new(&ctx).expect("renderer");
    let first = r.render(&scene, &RenderOptions::default()).expect("render");
    let again = r.render(&scene, &RenderOptions::default()).expect("render");
    let mut fresh = Renderer::new(&ctx).expect("renderer");
    let third = fresh
        .render(&scene, &RenderOptions::default())
        .expect("render");
    assert_no_messages(log.take(), "determinism");
    assert!(first.pixels == again.pixels, "the same renderer twice");
    assert!(first.pixels == third.pixels, "a fresh renderer");
}

#[test]
fn the_last_of_sixty_moving_frames_in_flight_equals_a_fresh_render_of_its_state() {
    let (ctx, log) = context();
    let base = moving_scene(SIZE);
    let mut r = Renderer::new(&ctx).expect("renderer");
    let mut prepared = r.prepare(&base).expect("prepare");
    let last = run_frames(&mut r, &mut prepared, &base, 0..60);
    let (fresh_ctx, fresh_log) = context();
    let mut fresh = Renderer::new(&fresh_ctx).expect("renderer");
    let expected = fresh
        .render(&at_frame(&base, 59), &RenderOptions::default())
        .expect("render");
    assert_no_messages(log.take(), "60 frames");
    assert_no_messages(fresh_log.take(), "fresh render");
    let differing = last
        .pixels
        .iter()
        .zip(&expected.pixels)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(last.pixels.len(), expected.pixels.len());
    assert_eq!(differing, 0, "{differing} pixels differ");
}
