//! Beyond the lecture's D2: soft shadows from a light of size (PCSS) beside the reference's
//! area-light truth, and cascaded maps on a large floor beside one map of the same memory.

use super::{add, camera, check, floor, lambert, pixel_of, point, stage};
use crate::gallery::{Expected, Figure, Panel, Source};
use crate::geometry::primitives;
use crate::render::{DebugView, RenderOptions};
use crate::scene::{Light, LightKind, Scene, ShadowTechnique};
use glam::{Mat4, Vec3};

/// A slab floating 1.5 over a floor under a point light of radius 0.5, 4 above it.
fn floating_slab(w: u32, h: u32, technique: ShadowTechnique) -> Scene {
    let mut s = stage(
        w,
        h,
        camera(Vec3::new(0.0, 4.5, 4.5), Vec3::new(0.0, 0.0, 0.3)),
    );
    s.ambient = Vec3::splat(0.15);
    floor(&mut s, 12.0, lambert(Vec3::splat(0.7)));
    add(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0))
            * Mat4::from_scale(Vec3::new(1.2, 0.1, 1.2)),
        lambert(Vec3::new(0.7, 0.4, 0.3)),
    );
    let mut l = point(Vec3::new(0.3, 5.5, -0.2), 1.0);
    l.shadow = technique;
    l.radius = 0.5;
    l.shadow_map_size = 1024;
    l.pcf_kernel = 5;
    s.lights.push(l);
    s
}

pub(super) fn soft_shadows(w: u32, h: u32) -> Figure {
    let pcss = floating_slab(w, h, ShadowTechnique::Pcss);
    let mut truth = Panel::ash("reference: the disc's unoccluded share", pcss.clone());
    truth.source = Source::Reference;
    // Straight under the slab's centre, in its umbra: no ray to the disc gets past it.
    let umbra = pixel_of(&pcss, Vec3::new(0.2, 0.0, -0.1));
    let difference = |label: &str, a: usize| Panel::difference(label, pcss.clone(), a, 3, 8);
    Figure {
        name: "soft-shadows",
        title: "Soft shadows: hard, PCF, PCSS and the area light's truth",
        caption: "D2 with a light of size (radius 0.5): one depth test (hard), a fixed 5 x 5 PCF kernel, and PCSS, whose blocker search and similar triangles widen the penumbra with the blocker's height over the floor, beside the reference's truth (the unoccluded share of the light's disc, by 64 stratified shadow rays) and the differences |PCSS - truth| and |hard - truth|, x 8.".into(),
        panels: vec![
            Panel::ash("map (hard)", floating_slab(w, h, ShadowTechnique::Map)),
            Panel::ash("PCF 5 x 5", floating_slab(w, h, ShadowTechnique::Pcf)),
            Panel::ash("PCSS", pcss.clone()),
            truth,
            difference("|PCSS - truth| x 8", 2),
            difference("|hard - truth| x 8", 0),
        ],
        check: check(3, umbra, Expected::Linear(Vec3::splat(0.15 * 0.7)), "in the umbra: ambient only, I_a k_a"),
    }
}

/// Posts 3 tall from 2 to 100 units away on a 600-unit floor under a low sun
/// (assets/scenes/cascades.toml built in code); the first post is object 1.
fn post_field(w: u32, h: u32, cascades: u32, size: u32) -> Scene {
    let mut s = stage(
        w,
        h,
        camera(Vec3::new(0.0, 8.0, 8.0), Vec3::new(0.0, 0.0, -30.0)),
    );
    s.ambient = Vec3::splat(0.15);
    floor(&mut s, 600.0, lambert(Vec3::splat(0.7)));
    for (i, z) in [-2.0f32, -5.0, -9.0, -15.0, -25.0, -40.0, -65.0, -100.0]
        .into_iter()
        .enumerate()
    {
        let x = if i % 2 == 0 { -1.0 } else { 1.0 } * (2.0 - z * 0.3);
        let width = 0.35 * (-z / 5.0).max(1.0);
        add(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new(x, 1.5, z))
                * Mat4::from_scale(Vec3::new(width, 3.0, width)),
            lambert(Vec3::new(0.6, 0.35, 0.25)),
        );
    }
    let mut sun = Light::new(LightKind::Directional {
        direction: SUN.normalize(),
    });
    sun.shadow = ShadowTechnique::Pcf;
    sun.shadow_map_size = size;
    sun.cascades.count = cascades;
    s.lights.push(sun);
    s
}

const SUN: Vec3 = Vec3::new(0.6, -0.35, -0.7);

pub(super) fn cascades(w: u32, h: u32) -> Figure {
    let four = post_field(w, h, 4, 1024);
    let mut rays = Panel::ash("reference: shadow rays", four.clone());
    rays.source = Source::Reference;
    let mut slices = Panel::ash("--debug cascades", four.clone());
    slices.options = RenderOptions {
        debug: Some(DebugView::Cascades),
        debug_light: 0,
        ..RenderOptions::default()
    };
    // The first post's axis at half its height, carried along the sun to the floor: inside
    // its shadow.
    let d = SUN.normalize();
    let shadowed = Vec3::new(-2.6, 1.5, -2.0) + d * (1.5 / -d.y);
    Figure {
        name: "cascades",
        title: "Cascaded shadow maps on a large floor",
        caption: "D2 over a 600-unit floor: one 2048^2 map fitted to the whole floor spends a texel on 0.3 units and loses the near posts' thin shadows; four 1024^2 cascades (the same memory), each over one slice of the view, keep them, as the reference's shadow rays show; the last panel colours the cascade each pixel reads (red, green, blue, yellow).".into(),
        panels: vec![
            Panel::ash("one map, 2048^2", post_field(w, h, 1, 2048)),
            Panel::ash("four cascades, 1024^2", four),
            rays,
            slices,
        ],
        check: check(1, pixel_of(&post_field(w, h, 4, 1024), shadowed), Expected::Linear(Vec3::splat(0.15 * 0.7)), "in the first post's shadow: ambient only, I_a k_a"),
    }
}
