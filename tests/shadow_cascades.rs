//! Cascaded shadow maps (geometry/cascades.rs) against the reference's shadow rays: thin
//! posts from near to far on a floor hundreds of units wide, lit by a directional light.
//! One map fitted to the whole floor loses the posts' shadows; four cascades of the same
//! size keep them.

use crate::common;

use common::scenes::{add_material, add_object, camera, empty, lambert};
use common::shadows::{agreement, shadow_mask, Agreement};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions};
use senka::scene::{Light, LightKind, Scene, ShadowTechnique};

/// A 600 x 600 floor (object 0) with posts 3 tall every few units along the view, out to
/// 140 units away: 0.35 wide up to 8 units away (thinner than one map's texel of 0.6 units),
/// wider beyond, so that their shadows stay a few pixels wide in the far cascades too; the
/// sun low and ahead, so that each post's shadow runs away from the camera, long.
fn post_field(cascades: u32, technique: ShadowTechnique) -> Scene {
    let mut s = empty(
        320,
        200,
        camera(Vec3::new(0.0, 8.0, 8.0), Vec3::new(0.0, 0.0, -30.0)),
    );
    let floor = add_material(&mut s, lambert(0.8, 0.0));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(600.0)),
        Mat4::IDENTITY,
        floor,
    );
    let post = add_material(&mut s, lambert(0.6, 0.0));
    for (i, z) in [-2.0f32, -5.0, -9.0, -15.0, -25.0, -40.0, -65.0, -100.0]
        .into_iter()
        .enumerate()
    {
        // Alternately left and right of the view axis, spreading with distance.
        let x = if i % 2 == 0 { -1.0 } else { 1.0 } * (2.0 - z * 0.3);
        let w = 0.35 * (-z / 5.0).max(1.0);
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new(x, 1.5, z)) * Mat4::from_scale(Vec3::new(w, 3.0, w)),
            post,
        );
    }
    let mut sun = Light::new(LightKind::Directional {
        direction: Vec3::new(0.6, -0.35, -0.7).normalize(),
    });
    sun.shadow = technique;
    sun.shadow_map_size = 1024;
    sun.cascades.count = cascades;
    // The sun's own size, for pcss.
    sun.angular_radius_deg = 0.27;
    s.lights.push(sun);
    s
}

fn floor_agreement(scene: &Scene) -> (Agreement, f64) {
    let gpu = shadow_mask(scene, 0);
    let reference = senka::reference::render(scene);
    let a = agreement(&gpu, &reference, 0, 0);
    let overall = 1.0 - (a.false_shadow + a.missed_shadow) as f64 / a.receiver as f64;
    (a, overall)
}

// Measured on this scene: one 1024^2 map finds 43% (map), 8% (pcf) and 46% (pcss, the
// sun's 0.27 degrees) of the shadowed floor pixels; four cascades 100%, with no false
// shadow; the first cascade alone would
// miss 8.6% of them (recall 0.914), so the later cascades are tested too.
#[test]
fn four_cascades_keep_the_thin_posts_shadows_one_map_loses() {
    for technique in [
        ShadowTechnique::Map,
        ShadowTechnique::Pcf,
        ShadowTechnique::Pcss,
    ] {
        let (one, one_overall) = floor_agreement(&post_field(1, technique));
        let (four, four_overall) = floor_agreement(&post_field(4, technique));
        println!("{technique:?}: one map {one:?}, overall {one_overall:.4}");
        println!("{technique:?}: four cascades {four:?}, overall {four_overall:.4}");
        assert!(four.true_shadow + four.missed_shadow > 300, "{four:?}");
        assert!(
            four.recall >= 0.97,
            "{technique:?}: cascades' recall {}",
            four.recall
        );
        assert!(
            four_overall >= 0.995,
            "{technique:?}: cascades agree on {four_overall}"
        );
        assert!(
            one.recall < 0.97,
            "{technique:?}: one map's recall {}",
            one.recall
        );
    }
}

#[test]
fn the_cascades_view_shows_finer_maps_nearer() {
    // Up the image's centre column the floor recedes: the cascade index never falls, and
    // at least three of the four cascades show; the sky (no surface) is black.
    let scene = post_field(4, ShadowTechnique::Pcf);
    let out = common::render_with(
        &scene,
        &RenderOptions {
            debug: Some(DebugView::Cascades),
            debug_light: 0,
            ..RenderOptions::default()
        },
    );
    let index = |c: [u8; 3]| match c {
        [255, 0, 0] => Some(0),
        [0, 255, 0] => Some(1),
        [0, 0, 255] => Some(2),
        [255, 255, 0] => Some(3),
        [0, 0, 0] => None,
        other => panic!("not a cascade colour: {other:?}"),
    };
    let x = out.width / 2 + 20;
    let column: Vec<Option<u32>> = (0..out.height)
        .rev()
        .map(|y| index(common::pixel(&out, x, y)))
        .collect();
    let seen: Vec<u32> = column.iter().flatten().copied().collect();
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{column:?}");
    let mut distinct = seen.clone();
    distinct.dedup();
    assert!(distinct.len() >= 3, "{column:?}");
    assert_eq!(column.last(), Some(&None), "the sky");
}
