//! The diagnostic images of `--debug` against the reference backend's, and against what
//! they mean: the floor's normal, a light without shadows seeing everything.

use crate::common;

use common::compare::{check, Bounds};
use common::scenes::*;
use glam::{Mat4, Vec3};
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions};
use senka::scene::*;

/// normals = round(255 (n * 0.5 + 0.5)) of the shading normal, the same on both backends;
/// on the floor, whose normal is +y, that is (127.5 -> 127 or 128, 255, 127 or 128).
#[test]
fn normals_view_matches_the_reference() {
    let mut s = shadow_stage(96, true);
    s.lights.push(stage_light("point", ShadowTechnique::None));
    let gpu = common::render_with(
        &s,
        &RenderOptions {
            debug: Some(DebugView::Normals),
            debug_light: 0,
            ..RenderOptions::default()
        },
    );
    let reference = senka::reference::render(&s);
    // Measured: 8192 surface px compared, the mask 11.1% of the image.
    let bounds = Bounds {
        tolerance: 1,
        min_surface: 6500,
        max_masked: 0.14,
    };
    let c = check(
        "normals view",
        &gpu,
        &reference,
        &reference.debug_normals(),
        bounds,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("normals: {c}");
    let mut floor = 0;
    for (i, hit) in reference.hits.iter().enumerate() {
        if hit.as_ref().is_some_and(|h| h.object == 0) && !reference.discontinuity[i] {
            let [r, g, b] = gpu.pixels[i];
            assert!(
                g == 255 && (127..=128).contains(&r) && (127..=128).contains(&b),
                "the floor's normal (0, 1, 0) shows as {:?} at pixel {i}",
                gpu.pixels[i]
            );
            floor += 1;
        }
    }
    assert!(floor > 2000, "{floor} floor px");
}

/// shadow-mask of a hard shadow map and of a volume light: 255 lit, 0 shadowed, exactly as
/// the reference's shadow rays say, away from shadow edges (the mask).
#[test]
fn shadow_mask_view_matches_the_reference() {
    for technique in [ShadowTechnique::Map, ShadowTechnique::Volume] {
        let mut s = shadow_stage(96, true);
        s.lights.push(stage_light("directional", technique));
        // A second light, so the view is shown to pick the one asked for.
        s.lights.push(stage_light("point", ShadowTechnique::None));
        let gpu = common::shadows::shadow_mask(&s, 0);
        let reference = senka::reference::render(&s);
        // Measured: 7535 surface px compared, 0 over a tolerance of 0, the mask 18.2%.
        let bounds = Bounds {
            tolerance: 0,
            min_surface: 6000,
            max_masked: 0.23,
        };
        let c = check(
            &format!("shadow mask {technique:?}"),
            &gpu,
            &reference,
            &reference.debug_shadow_mask(0),
            bounds,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        println!("shadow mask, {technique:?}: {c}");
        let shadowed = gpu.pixels.iter().filter(|p| **p == [0; 3]).count();
        assert!(shadowed > 500, "{technique:?}: {shadowed} px in shadow");
    }
}

/// A light without shadows sees everything: the whole sphere is 255 and the background 0,
/// nothing in between, and the sphere covers the pixels the reference's rays hit.
#[test]
fn shadow_mask_of_an_unshadowed_light_is_255_on_the_whole_sphere() {
    let mut s = empty(32, 32, camera(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO));
    let m = add_material(&mut s, lambert(0.5, 0.5));
    add_object(&mut s, primitives::sphere(16, 8), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(0.0, 0.0, 3.0)));
    let gpu = common::shadows::shadow_mask(&s, 0);
    let reference = senka::reference::render(&s);
    let (mut sphere, mut background) = (0, 0);
    for (i, (p, hit)) in gpu.pixels.iter().zip(&reference.hits).enumerate() {
        assert!(
            *p == [255; 3] || *p == [0; 3],
            "pixel {i} is {p:?}: neither lit (255) nor background (0)"
        );
        if reference.discontinuity[i] {
            continue; // the silhouette: covered or not, but 0 or 255 (checked above)
        }
        match hit {
            Some(_) => {
                assert_eq!(*p, [255; 3], "sphere pixel {i}");
                sphere += 1;
            }
            None => {
                assert_eq!(*p, [0; 3], "background pixel {i}");
                background += 1;
            }
        }
    }
    println!("unshadowed light: {sphere} sphere px all 255, {background} background px all 0");
    assert!(sphere > 300 && background > 300, "{sphere}, {background}");
}
