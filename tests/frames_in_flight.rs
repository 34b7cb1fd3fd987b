//! Frames in flight and resources by lifetime, with the validation layer's synchronisation
//! validation on (this test binary turns it on before its first device is made):
//! - 200 frames of a scene whose shadowed lights move every frame, submitted two ahead,
//!   each equal byte for byte to a single-frame render of the same state (what a race on a
//!   per-frame ring would break, and a static scene would hide);
//! - 60 frames of a camera circling sorted transparent surfaces, the same way;
//! - a resize between two frames rebuilds the targets only, and gives a fresh render's image;
//! - a second frame of the same scene uploads only per-frame data.

use crate::common;

use common::scenes::{
    add_material, add_object, moving_stage, moving_stage_at, shadow_stage, stage_light,
};
use glam::{Mat4, Vec3};
use senka::geometry::primitives;
use senka::render::{RenderOptions, Renderer};
use senka::scene::{Material, Scene, ShadowTechnique, SortMode, TransparencyOrder};
use std::collections::VecDeque;

/// A renderer of its own with validation and synchronisation validation on.
fn renderer() -> Renderer {
    Renderer::new(&common::validating_context()).expect("renderer")
}

fn assert_no_messages(r: &Renderer, what: &str) {
    common::assert_no_messages(r.context().take_validation_messages(), what);
}

/// The moving stage with a dim unshadowed fill light, at `size` pixels.
fn moving_scene(size: u32) -> Scene {
    let mut s = moving_stage(size, 256);
    let mut fill = stage_light("spot", ShadowTechnique::None);
    fill.intensity = Vec3::splat(0.3);
    s.lights.push(fill);
    s
}

/// Frame `i`'s state: the lights move every frame, one period over the whole run.
fn at_frame(base: &Scene, i: usize) -> Scene {
    moving_stage_at(base, i, 200)
}

/// `frames` frames of `state_of(i)`, submitted two ahead on one renderer, each compared
/// byte for byte with a single-frame render of its state on another; returns the streaming
/// renderer's counters.
fn stream_equals_single_renders(
    base: &Scene,
    frames: usize,
    state_of: impl Fn(usize) -> Scene,
    what: &str,
) -> senka::render::Counters {
    let mut stream = renderer();
    let mut single = Renderer::new(stream.context()).expect("second renderer");
    let options = RenderOptions::default();
    let mut prepared = stream.prepare(base).expect("prepare");
    let mut pending = VecDeque::new();
    let mut compared = 0;
    let mut check = |stream: &mut Renderer, (i, state, ticket): (usize, Scene, _)| {
        let out = stream.finish(ticket).expect("finish");
        let expected = single.render(&state, &options).expect("single render");
        assert_eq!(out.pixels.len(), expected.pixels.len());
        let differing = out
            .pixels
            .iter()
            .zip(&expected.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "{what}, frame {i}: {differing} pixels differ from a single-frame render of its state"
        );
        compared += 1;
    };
    for i in 0..frames {
        let state = state_of(i);
        let ticket = stream
            .submit(&mut prepared, &state, &options, true)
            .expect("submit");
        pending.push_back((i, state, ticket));
        // Two frames in flight: collect the older one only once the next is submitted.
        if pending.len() > 2 {
            check(&mut stream, pending.pop_front().unwrap());
        }
    }
    while let Some(p) = pending.pop_front() {
        check(&mut stream, p);
    }
    assert_eq!(compared, frames);
    assert_no_messages(&stream, what);
    stream.counters()
}

#[test]
fn two_hundred_moving_frames_in_flight_equal_single_renders() {
    let base = moving_scene(72);
    let c =
        stream_equals_single_renders(&base, 200, |i| at_frame(&base, i), "200 frames in flight");
    println!("200 frames in flight: {c:?}");
    assert_eq!(
        (
            c.scene_uploads,
            c.volume_uploads,
            c.target_builds,
            c.atlas_builds
        ),
        (1, 1, 1, 1),
        "one upload of everything a moving light does not change"
    );
}

/// T4 per frame: the camera circles a two-sided glass torus whose triangles are sorted far
/// to near (`sort = "triangles"`) and a glass pane, under `exact`, so every frame writes its
/// own sorted index list and order while the previous frame may still read its own.
#[test]
fn transparent_frames_in_flight_sort_their_own_triangles() {
    let mut base = moving_scene(64);
    base.render.transparency_order = TransparencyOrder::Exact;
    let glass = add_material(
        &mut base,
        Material {
            kd: Vec3::new(0.2, 0.5, 0.8),
            ka: Vec3::new(0.2, 0.5, 0.8),
            transmission: 0.6,
            two_sided: true,
            ..Material::default()
        },
    );
    let torus = add_object(
        &mut base,
        primitives::torus(0.6, 0.2, 24, 12),
        Mat4::from_translation(Vec3::new(0.2, 1.0, 0.9)) * Mat4::from_rotation_x(1.1),
        glass,
    );
    base.objects[torus].casts_shadows = false;
    base.objects[torus].sort = SortMode::Triangles;
    let pane = add_object(
        &mut base,
        primitives::plane(glam::Vec2::splat(1.5)),
        Mat4::from_translation(Vec3::new(-0.3, 0.9, 1.4)) * Mat4::from_rotation_x(1.4),
        glass,
    );
    base.objects[pane].casts_shadows = false;
    let state_of = |i: usize| {
        let mut s = at_frame(&base, i);
        let t = std::f32::consts::TAU * i as f32 / 60.0;
        s.camera.position = Vec3::new(3.0 * t.sin(), 3.0, 3.0 * t.cos());
        s
    };
    let c = stream_equals_single_renders(&base, 60, state_of, "60 transparent frames in flight");
    println!("60 transparent frames in flight: {c:?}");
    assert_eq!((c.scene_uploads, c.target_builds), (1, 1), "{c:?}");
}

#[test]
fn a_resize_rebuilds_the_targets_only() {
    let mut r = renderer();
    let mut s = moving_scene(64);
    let first = r.render(&s, &RenderOptions::default()).expect("render");
    let before = r.counters();
    s.render.width = 80;
    s.render.height = 56;
    let resized = r.render(&s, &RenderOptions::default()).expect("render");
    let after = r.counters();
    assert_no_messages(&r, "resize");
    println!("before the resize {before:?}, after {after:?}");
    assert_eq!(after.scene_uploads, before.scene_uploads, "no mesh upload");
    assert_eq!(after.volume_uploads, before.volume_uploads);
    assert_eq!(after.atlas_builds, before.atlas_builds);
    assert_eq!(after.target_builds, before.target_builds + 1);
    assert_eq!((first.width, resized.width, resized.height), (64, 80, 56));
    let mut fresh = renderer();
    let expected = fresh.render(&s, &RenderOptions::default()).expect("render");
    assert!(
        resized.pixels == expected.pixels,
        "the resized frame equals a fresh render at the new size"
    );
    assert_eq!(fresh.counters().scene_uploads, 1);
}

#[test]
fn a_second_frame_uploads_only_per_frame_data() {
    let mut r = renderer();
    let s = moving_scene(48);
    let a = r.render(&s, &RenderOptions::default()).expect("render");
    let moved = at_frame(&s, 17);
    let b = r.render(&moved, &RenderOptions::default()).expect("render");
    let c = r.counters();
    assert_eq!(
        (c.frames, c.scene_uploads, c.target_builds),
        (2, 1, 1),
        "{c:?}"
    );
    assert!(a.pixels != b.pixels, "the moved lights changed the image");
    // Another scene (a new mesh) is uploaded anew.
    let other = shadow_stage(48, false);
    r.render(&other, &RenderOptions::default()).expect("render");
    assert_eq!(r.counters().scene_uploads, 2);
    assert_no_messages(&r, "uploads");
}
