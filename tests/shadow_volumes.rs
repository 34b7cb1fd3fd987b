//! D3: depth-fail stencil shadow volumes against the reference's shadow rays: closed,
//! open and non-manifold casters, the camera inside a volume, stencil counts, MSAA edges
//! and several lights.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::shadows::{agreement, shadow_mask};
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions};
use senka::scene::*;

/// Floor + cube + sphere + torus for point, spot and directional lights: precision and
/// recall of the shadowed class >= 99.5%.
#[test]
fn volumes_agree_with_shadow_rays_for_every_light_kind() {
    for kind in ["directional", "spot", "point"] {
        let mut s = shadow_stage(192, true);
        s.lights.push(stage_light(kind, ShadowTechnique::Volume));
        let a = agreement(&shadow_mask(&s, 0), &senka::reference::render(&s), 0, 0);
        println!("volume, {kind}: {a}");
        a.assert_covers(0.15, kind);
        a.assert_agrees(0.995, kind);
        // Measured: 7.1% / 7.5% / 6.8% of the floor masked (directional / spot / point).
        a.assert_masked_at_most(0.10, kind);
        // And the lit image itself matches the reference.
        // Measured: 33370-33881 surface px compared, the mask 8.1-9.5% of the image.
        assert_matches_reference(&format!("volume-lit stage, {kind}"), &s, 2, 27_000, 0.12);
    }
}

/// A camera in the shadow of a large occluder sits inside its volume: depth-fail still
/// agrees; depth-pass, whose counts the near plane cuts open, is shown to fail there.
#[test]
fn depth_fail_survives_the_camera_inside_a_volume_and_depth_pass_does_not() {
    let mut s = empty(
        128,
        128,
        camera(Vec3::new(0.0, 1.0, 2.5), Vec3::new(0.0, 0.0, -0.5)),
    );
    s.ambient = Vec3::splat(0.2);
    let m = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(20.0)),
        Mat4::IDENTITY,
        m,
    );
    // A roof high above the camera, covering it and the near half of the floor it sees.
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(0.0, 3.0, 2.0))
            * Mat4::from_scale(Vec3::new(8.0, 0.2, 4.0)),
        m,
    );
    s.lights.push(Light {
        shadow: ShadowTechnique::Volume,
        ..directional(Vec3::new(0.0, -1.0, 0.0))
    });
    let reference = senka::reference::render(&s);
    let mut figures = vec![];
    for method in [VolumeMethod::ZFail, VolumeMethod::ZPass, VolumeMethod::Auto] {
        let mut s = s.clone();
        s.render.shadow_volume_method = method;
        let a = agreement(&shadow_mask(&s, 0), &reference, 0, 0);
        println!("camera inside the volume, {method:?}: {a}");
        // Measured: 2.9% of the floor masked.
        a.assert_masked_at_most(0.04, &format!("{method:?}"));
        assert!(
            a.coverage > 0.15 && a.coverage < 0.85,
            "both lit and shadowed floor in view: {a}"
        );
        figures.push(a);
    }
    figures[0].assert_agrees(0.995, "depth-fail");
    let zpass = figures[1];
    assert!(
        zpass.precision < 0.9 || zpass.recall < 0.9,
        "depth-pass must fail with the camera inside a volume: {zpass}"
    );
    // auto must notice the camera may be inside and count depth-fail.
    figures[2].assert_agrees(0.995, "auto");
}

/// The stencil debug view: count 1 behind one closed convex occluder, 2 where two overlap.
#[test]
fn stencil_counts_are_one_behind_one_occluder_and_two_behind_two() {
    let mut s = empty(
        128,
        128,
        camera(Vec3::new(0.0, 6.0, 4.0), Vec3::new(0.5, 0.0, 0.0)),
    );
    let m = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(12.0)),
        Mat4::IDENTITY,
        m,
    );
    let cubes = [
        (Vec3::new(-0.6, 1.0, 0.0), 1.0),
        (Vec3::new(-0.6, 2.5, 0.0), 1.0),
    ];
    for (c, size) in cubes {
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(c) * Mat4::from_scale(Vec3::splat(size)),
            m,
        );
    }
    let travel = Vec3::new(0.6, -1.0, 0.0).normalize();
    s.lights.push(Light {
        shadow: ShadowTechnique::Volume,
        ..directional(travel)
    });
    let stencil = render_with(
        &s,
        &RenderOptions {
            debug: Some(DebugView::Stencil),
            debug_light: 0,
            ..RenderOptions::default()
        },
    );
    let reference = senka::reference::render(&s);
    let (mut seen, mut masked) = ([0usize; 3], 0);
    for (i, hit) in reference.hits.iter().enumerate() {
        let Some(h) = hit.as_ref().filter(|h| h.object == 0) else {
            continue;
        };
        if reference.discontinuity[i] {
            masked += 1;
            continue;
        }
        // How many cubes the ray from this floor point toward the light passes through.
        let count = cubes
            .iter()
            .filter(|(c, size)| {
                ray_hits_box(
                    h.position,
                    -travel,
                    *c - Vec3::splat(size * 0.5),
                    *c + Vec3::splat(size * 0.5),
                )
            })
            .count();
        assert_eq!(
            stencil.pixels[i][0] as usize,
            64 * count,
            "floor at {} behind {count} cube(s)",
            h.position
        );
        seen[count] += 1;
    }
    let floor = seen.iter().sum::<usize>() + masked;
    println!(
        "stencil: {} px lit (0), {} px behind one cube (1), {} px behind both (2); {masked} of {floor} floor px masked",
        seen[0], seen[1], seen[2]
    );
    assert!(seen.iter().all(|n| *n > 100), "{seen:?}");
    // Measured: 480 of 14242 floor px masked (3.4%).
    assert!(
        masked * 100 <= floor * 5,
        "{masked} of {floor} floor px masked"
    );
}

fn ray_hits_box(origin: Vec3, dir: Vec3, lo: Vec3, hi: Vec3) -> bool {
    let inv = dir.recip();
    let (t0, t1) = ((lo - origin) * inv, (hi - origin) * inv);
    let near = t0.min(t1).max_element();
    let far = t0.max(t1).min_element();
    far >= near.max(0.0)
}

/// msaa = 4: the stencil test is per sample, so a shadow edge is antialiased like a
/// geometry edge: its pixels equal the reference's four-ray average.
#[test]
fn msaa_shadow_edges_average_the_four_sample_rays() {
    let mut s = shadow_stage(96, false);
    s.render.msaa = 4;
    s.lights.push(Light {
        shadow: ShadowTechnique::Volume,
        ..directional(Vec3::new(0.45, -1.0, 0.3))
    });
    let gpu = render(&s);
    let reference = senka::reference::Reference::new(&s);
    let (mut edges, mut ambiguous) = (0, 0);
    for y in 0..96 {
        for x in 0..96 {
            let at = |o: &[f32; 2]| Vec2::new(x as f32 + o[0], y as f32 + o[1]);
            let samples = msaa_samples(&reference, x, y);
            // Only shadow edges: every sample on the floor, visibility split between them.
            if !samples
                .iter()
                .all(|s| s.hit.as_ref().is_some_and(|h| h.object == 0))
            {
                continue;
            }
            let lit = samples.iter().filter(|s| s.visibility[0] > 0.5).count();
            if lit == 0 || lit == 4 {
                continue;
            }
            // A sample within 0.02 px of the shadow's edge may fall either way in f32.
            let near_edge = senka::spec::MSAA4_POSITIONS
                .iter()
                .zip(&samples)
                .any(|(o, s)| {
                    [(0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02)]
                        .iter()
                        .any(|(dx, dy)| {
                            reference.sample(at(o) + Vec2::new(*dx, *dy)).visibility[0]
                                != s.visibility[0]
                        })
                });
            if near_edge {
                ambiguous += 1;
                continue;
            }
            assert_close(
                pixel(&gpu, x, y),
                resolved_code(&samples),
                2,
                &format!("shadow-edge pixel ({x}, {y}), {lit}/4 samples lit"),
            );
            edges += 1;
        }
    }
    println!("msaa: {edges} shadow-edge pixels equal the four-ray average ({ambiguous} left out: a sample within 0.02 px of the edge)");
    assert!(
        edges > 50 && ambiguous * 4 < edges,
        "{edges} compared, {ambiguous} ambiguous"
    );
}

/// Two volume lights: the four regions (lit by both, by one, by the other, by none) have
/// the reference's intensities.
#[test]
fn two_volume_lights_give_four_regions() {
    let mut s = shadow_stage(128, false);
    s.lights.push(Light {
        shadow: ShadowTechnique::Volume,
        intensity: Vec3::new(0.6, 0.5, 0.4),
        ..directional(Vec3::new(0.6, -1.0, 0.2))
    });
    s.lights.push(Light {
        shadow: ShadowTechnique::Volume,
        intensity: Vec3::new(0.3, 0.4, 0.6),
        ..point(Vec3::new(-0.8, 2.8, 1.5))
    });
    // Measured: 14400 surface px compared, the mask 12.1% of the image.
    let (_, reference, _) = assert_matches_reference("two volume lights", &s, 2, 11_500, 0.15);
    let mut regions = [0usize; 4];
    for (i, hit) in reference.hits.iter().enumerate() {
        if hit.as_ref().is_some_and(|h| h.object == 0) && !reference.discontinuity[i] {
            let a = (reference.light_visibility[0][i] > 0.5) as usize;
            let b = (reference.light_visibility[1][i] > 0.5) as usize;
            regions[a * 2 + b] += 1;
        }
    }
    println!("regions (none, second only, first only, both): {regions:?}");
    assert!(regions.iter().all(|n| *n > 50), "{regions:?}");
}

/// Open and non-manifold casters (the teapot's 192 and the bunny's 223 boundary edges, the
/// res2 dragon's duplicate opposite-winding pairs and 4-8-triangle edges): no light leaks
/// through, precision and recall >= 99% against shadow rays, for a point and a directional
/// light.
#[test]
fn open_and_non_manifold_meshes_cast_shadows_without_leaks() {
    for (file, height) in [
        ("utah_teapot_bezier.obj", 1.5),
        ("stanford_bunny.obj", 1.5),
        ("stanford_dragon_vrip_res2.obj", 1.4),
    ] {
        for light in [
            point(Vec3::new(-0.6, 2.0, -0.8)),
            directional(Vec3::new(0.9, -1.0, 0.6)),
        ] {
            let mut s = empty(
                160,
                160,
                camera(Vec3::new(0.0, 2.6, 2.6), Vec3::new(0.4, 0.2, -0.4)),
            );
            s.ambient = Vec3::splat(0.2);
            let m = add_material(&mut s, lambert(0.7, 0.5));
            add_object(
                &mut s,
                primitives::plane(Vec2::splat(12.0)),
                Mat4::IDENTITY,
                m,
            );
            add_model(&mut s, file, height, Vec3::ZERO, m);
            s.lights.push(Light {
                shadow: ShadowTechnique::Volume,
                ..light
            });
            let a = agreement(&shadow_mask(&s, 0), &senka::reference::render(&s), 0, 0);
            let kind = if light.position().is_some() {
                "point"
            } else {
                "directional"
            };
            println!("{file}, {kind}: {a}");
            // Measured: 5.4-9.2% of the floor masked (the dragon's point light the most).
            a.assert_masked_at_most(0.12, &format!("{file}, {kind}"));
            assert!(a.coverage > 0.05, "{file}: the shadow is in view: {a}");
            assert!(
                a.precision >= 0.99 && a.recall >= 0.99,
                "{file}, {kind}: {a}"
            );
        }
    }
}

/// A volume light with a `range` is scissored to its screen bounds (stencil clear, volumes
/// and lighting), and the next volume light still clears and counts the whole screen.
#[test]
fn ranged_volume_lights_are_scissored_and_exact() {
    let mut s = shadow_stage(128, true);
    // Far from the camera, reaching the floor around the torus.
    let mut ranged = Light {
        shadow: ShadowTechnique::Volume,
        ..point(Vec3::new(0.8, 1.3, -1.8))
    };
    ranged.range = Some(1.8);
    s.lights.push(ranged);
    s.lights.push(Light {
        intensity: Vec3::splat(0.4),
        ..stage_light("directional", ShadowTechnique::Volume)
    });
    // Measured: 13379 surface px compared, the mask 18.3% of the image.
    let (gpu, _, _) = assert_matches_reference("ranged volume light", &s, 2, 11_000, 0.22);
    let count = |label: &str| {
        gpu.stats
            .counts
            .iter()
            .find(|(l, _)| l == label)
            .map(|(_, v)| *v)
            .unwrap()
    };
    let (scissored, full) = (
        count("light 0: stencil pixels (scissor)"),
        count("light 1: stencil pixels (scissor)"),
    );
    println!("stencil pixels: light 0 (range 1.8) {scissored}, light 1 (no range) {full}");
    assert_eq!(full, 128 * 128);
    assert!(
        scissored < full * 9 / 10,
        "the ranged light is scissored: {scissored} of {full}"
    );
}

/// `auto` counts depth-pass where the camera provably sits outside every volume (and is
/// exact there), depth-fail where it may not (see the camera-inside test); a finite `far`
/// plane clamps the volumes' far caps instead of clipping them.
#[test]
fn auto_picks_depth_pass_outside_and_a_finite_far_plane_still_works() {
    let mut s = shadow_stage(128, true);
    s.render.shadow_volume_method = VolumeMethod::Auto;
    s.lights.push(stage_light("point", ShadowTechnique::Volume));
    let out = render(&s);
    let depth_pass = out
        .stats
        .counts
        .iter()
        .find(|(l, _)| l == "light 0: depth-pass counting")
        .unwrap()
        .1;
    assert_eq!(
        depth_pass, 1,
        "the camera is above the light and outside every volume"
    );
    let a = agreement(&shadow_mask(&s, 0), &senka::reference::render(&s), 0, 0);
    println!("auto (depth-pass chosen): {a}");
    a.assert_agrees(0.995, "agreement");
    // Measured: 10.1% of the floor masked.
    a.assert_masked_at_most(0.13, "auto");

    let mut s = shadow_stage(128, true);
    s.camera.far = Some(9.0);
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    let a = agreement(&shadow_mask(&s, 0), &senka::reference::render(&s), 0, 0);
    println!("finite far plane: {a}");
    a.assert_agrees(0.995, "agreement");
    // Measured: 10.6% of the floor masked.
    a.assert_masked_at_most(0.13, "finite far plane");
    // Measured: 14228 surface px compared, the mask 13.2% of the image.
    assert_matches_reference("finite far plane", &s, 2, 11_000, 0.16);
}
