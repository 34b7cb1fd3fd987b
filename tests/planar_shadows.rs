//! D1: projective planar shadows against the reference's shadow rays: point, spot and
//! directional lights on a receiver plane, the stencil clip at a small receiver's edge,
//! overlapping casters counted once, no z-fighting from 20 camera positions, and surfaces
//! that are no receivers left unshadowed; the darken style as planar_darken^k times the lit
//! value, in forward and deferred frames and where two planar lights' shadows overlap.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::shadows::{agreement, shadow_mask};
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::plan::StepKind;
use senka::scene::*;

/// The shadow stage (floor 0, cube 1, sphere 2) with the floor a planar receiver.
fn planar_stage(size: u32) -> Scene {
    let mut s = shadow_stage(size, false);
    s.objects[0].receives_planar_shadows = true;
    s
}

/// The planar step's GPU time in a frame's stats (ms).
fn planar_step_ms(out: &senka::render::RenderOutput) -> f64 {
    out.stats
        .step_ms(|k| matches!(k, StepKind::StencilPlanar { .. }))
        .unwrap_or(0.0)
}

/// A 1.6 x 1.6 receiver at y = 0 over a floor (no receiver) at y = -0.5, and a cube of
/// side 0.5 at (0.5, 1, 0) whose shadow from a point light at (-0.3, 3, 0) falls half off
/// the receiver. Returns the scene, the floor and the receiver.
fn small_receiver_stage() -> (Scene, usize, usize) {
    let mut s = empty(
        128,
        128,
        camera(Vec3::new(0.0, 3.5, 2.5), Vec3::new(0.0, 0.0, 0.0)),
    );
    s.ambient = Vec3::splat(0.2);
    let m = add_material(&mut s, lambert(0.7, 0.5));
    let floor = add_object(
        &mut s,
        primitives::plane(Vec2::splat(10.0)),
        Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)),
        m,
    );
    let receiver = add_object(
        &mut s,
        primitives::plane(Vec2::splat(1.6)),
        Mat4::IDENTITY,
        m,
    );
    s.objects[receiver].receives_planar_shadows = true;
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(0.5, 1.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5)),
        m,
    );
    s.lights.push(Light {
        shadow: ShadowTechnique::Planar,
        ..point(Vec3::new(-0.3, 3.0, 0.0))
    });
    (s, floor, receiver)
}

/// Point, spot and directional: precision and recall of the shadowed class on the floor
/// at least 99.5%, and the lit image (the cube and sphere too: no receivers, so unshadowed in
/// both backends) within 2/255 of the reference outside its mask; 1 and 4 samples.
#[test]
fn planar_shadows_agree_with_shadow_rays_for_every_light_kind() {
    for (kind, msaa) in [("directional", 1), ("spot", 1), ("point", 1), ("point", 4)] {
        let mut s = planar_stage(160);
        s.render.msaa = msaa;
        s.lights.push(stage_light(kind, ShadowTechnique::Planar));
        let mask = shadow_mask(&s, 0);
        let a = agreement(&mask, &senka::reference::render(&s), 0, 0);
        println!("planar, {kind}, {msaa} sample(s): {a}");
        a.assert_covers(0.15, kind);
        a.assert_agrees(0.995, kind);
        a.assert_masked_at_most(0.10, kind);
        let (gpu, _, _) = assert_matches_reference(
            &format!("planar stage, {kind}, {msaa} sample(s)"),
            &s,
            2,
            16_000,
            0.12,
        );
        println!(
            "planar stage, {kind}, {msaa} sample(s): planar step {:.2} ms",
            planar_step_ms(&gpu)
        );
    }
}

/// A small receiver (1.6 x 1.6) over a floor that receives nothing, a cube placed so its
/// flattened shadow falls half off the receiver: nothing outside the receiver is darkened
/// (the stencil clip), and the image matches the reference.
#[test]
fn a_shadow_hanging_over_a_small_receiver_is_clipped_at_its_edge() {
    let (s, floor, receiver) = small_receiver_stage();
    // The shadow does hang over: with the floor a receiver too, the reference shadows both.
    let mut both = s.clone();
    both.objects[floor].receives_planar_shadows = true;
    let r = senka::reference::render(&both);
    let shadowed_on = |o: usize| {
        (0..r.hits.len())
            .filter(|&i| r.hits[i].as_ref().is_some_and(|h| h.object == o))
            .filter(|&i| r.light_visibility[0][i] < 0.5)
            .count()
    };
    let (on_receiver, off_receiver) = (shadowed_on(receiver), shadowed_on(floor));
    println!("clip: shadow {on_receiver} px on the receiver, {off_receiver} px beyond it");
    assert!(on_receiver > 150 && off_receiver > 150);

    let mask = shadow_mask(&s, 0);
    let reference = senka::reference::render(&s);
    let a = agreement(&mask, &reference, 0, receiver);
    println!("clip, on the receiver: {a}");
    a.assert_agrees(0.995, "agreement");
    let dark_outside = (0..reference.hits.len())
        .filter(|&i| {
            reference.hits[i]
                .as_ref()
                .is_none_or(|h| h.object != receiver)
        })
        .filter(|&i| mask.pixels[i][0] < 255)
        .count();
    assert_eq!(dark_outside, 0, "pixels darkened outside the receiver");
    assert_matches_reference("planar clip at the receiver's edge", &s, 2, 10_000, 0.12);
}

/// Two cubes whose flattened shadows overlap: the overlap has one intensity, the single
/// caster's (the count is set, not incremented, and the light is skipped once).
#[test]
fn overlapping_casters_darken_once() {
    let build = |cubes: &[Vec3]| {
        let mut s = empty(
            128,
            128,
            camera(Vec3::new(0.0, 5.0, 3.0), Vec3::new(0.5, 0.0, 0.0)),
        );
        s.ambient = Vec3::splat(0.2);
        let m = add_material(&mut s, lambert(0.7, 0.5));
        let floor = add_object(
            &mut s,
            primitives::plane(Vec2::splat(12.0)),
            Mat4::IDENTITY,
            m,
        );
        s.objects[floor].receives_planar_shadows = true;
        for &c in cubes {
            add_object(
                &mut s,
                primitives::cube(),
                Mat4::from_translation(c) * Mat4::from_scale(Vec3::splat(0.8)),
                m,
            );
        }
        s.lights.push(Light {
            shadow: ShadowTechnique::Planar,
            ..directional(Vec3::new(0.5, -1.0, 0.2))
        });
        s
    };
    let (a, b) = (Vec3::new(-0.3, 1.0, 0.0), Vec3::new(-0.5, 1.9, -0.1));
    let both = build(&[a, b]);
    let image = render(&both);
    let (alone_a, alone_b) = (shadow_mask(&build(&[a]), 0), shadow_mask(&build(&[b]), 0));
    let lit_a = render(&build(&[a]));
    let reference = senka::reference::render(&both);
    let mut overlap = 0;
    for i in 0..image.pixels.len() {
        let floor = reference.hits[i].as_ref().is_some_and(|h| h.object == 0);
        if floor && alone_a.pixels[i][0] == 0 && alone_b.pixels[i][0] == 0 {
            overlap += 1;
            assert_eq!(image.pixels[i], lit_a.pixels[i], "pixel {i} in the overlap");
        }
    }
    println!("overlap: {overlap} floor px in both casters' shadows, each as one caster's");
    assert!(overlap > 200, "the shadows overlap on {overlap} px only");
    assert_matches_reference("planar overlap", &both, 2, 8_000, 0.12);
}

/// The flattened shadow lies in the receiver's plane; with no depth test it cannot fight
/// the receiver for depth: agreement of at least 99.5% from 20 camera positions, grazing ones too.
#[test]
fn no_z_fighting_from_twenty_camera_positions() {
    let mut worst: Option<common::shadows::Agreement> = None;
    for k in 0..20 {
        let angle = k as f32 * std::f32::consts::TAU / 20.0;
        // Heights from 0.25 (grazing the floor) to 5.
        let height = 0.25 + 4.75 * (k % 5) as f32 / 4.0;
        let distance = 3.5 + (k % 3) as f32;
        let mut s = planar_stage(80);
        s.camera = camera(
            Vec3::new(distance * angle.cos(), height, distance * angle.sin()),
            Vec3::new(0.0, 0.3, 0.0),
        );
        s.lights.push(stage_light("point", ShadowTechnique::Planar));
        let a = agreement(&shadow_mask(&s, 0), &senka::reference::render(&s), 0, 0);
        println!("camera {k} (height {height:.2}): {a}");
        a.assert_agrees(0.995, &format!("camera {k}"));
        if worst.is_none_or(|w| a.precision.min(a.recall) < w.precision.min(w.recall)) {
            worst = Some(a);
        }
    }
    println!("worst camera: {}", worst.expect("20 cameras"));
}

/// A planar light over a floor that is no receiver: the floor is lit everywhere (its
/// shadow-mask view all 255, the reference's visibility all 1) and the images agree.
#[test]
fn a_surface_that_is_no_receiver_is_unshadowed() {
    let mut s = planar_stage(96);
    s.objects[0].receives_planar_shadows = false;
    s.lights.push(stage_light("point", ShadowTechnique::Planar));
    let mask = shadow_mask(&s, 0);
    let reference = senka::reference::render(&s);
    assert!(
        mask.pixels.iter().all(|p| p[0] == 255),
        "a GPU pixel shadowed"
    );
    assert!(
        reference.light_visibility[0].iter().all(|&v| v == 1.0),
        "a reference pixel shadowed"
    );
    assert_matches_reference("planar light, no receiver", &s, 2, 6_000, 0.12);
}

/// D1 `planar_style = "darken"` (docs/interface.md): with planar_darken = 0.5 and 0, at
/// 1 and 4 samples, sRGB and linear, a floor pixel in the shadow is planar_darken times the
/// same pixel with the light unshadowed (`shadow = "none"`): within 2/255 of
/// encode(d * decode(lit code)), 1 for the lit code's own rounding (half a code, which
/// halving the value shrinks in linear but grows by up to 2^(1 - 1/2.4) / 2 = 0.75 code in
/// sRGB's power segment) and 1 for the two frames' different passes; with d = 0 exactly
/// black. Lit floor pixels and the cube and sphere (no receivers) equal the unshadowed
/// image within 1/255, and the image matches the reference within 2/255 outside its mask.
#[test]
fn darken_multiplies_shadowed_receiver_pixels_by_planar_darken() {
    for (d, msaa, encoding) in [
        (0.5, 1, Encoding::Srgb),
        (0.0, 1, Encoding::Linear),
        (0.5, 4, Encoding::Linear),
    ] {
        let mut s = planar_stage(128);
        s.render.msaa = msaa;
        s.render.encoding = encoding;
        s.render.planar_style = PlanarStyle::Darken;
        s.render.planar_darken = d;
        s.lights.push(stage_light("point", ShadowTechnique::Planar));
        let c = check_darken(&s);
        let (shadowed, max_shadowed) = (c.pixels[1], c.max_diff[1]);
        println!(
            "darken {d}, {msaa} sample(s), {encoding:?}: {shadowed} shadowed floor px, max diff from d * lit \
             {max_shadowed}/255; lit floor {}/255; cube and sphere {}/255",
            c.max_diff[0], c.max_other
        );
        assert!(shadowed > 1000, "only {shadowed} shadowed floor px");
        assert!(max_shadowed <= 2, "shadowed: {max_shadowed}/255");
        if d == 0.0 {
            assert_eq!(max_shadowed, 0, "shadowed floor pixels are not black");
        }
        assert!(
            c.max_diff[0] <= 1 && c.max_other <= 1,
            "{} {}",
            c.max_diff[0],
            c.max_other
        );
        assert_matches_reference(
            &format!("planar darken {d}, {msaa} sample(s), {encoding:?}"),
            &s,
            2,
            14_000,
            0.12,
        );
    }
}

/// What `check_darken` found: receiver pixels per number of shadowing planar lights k
/// (index k) and the largest difference from encode(d^k * decode(lit code)) in each class
/// (k = 0: the lit code itself), then the largest difference on non-receivers.
struct DarkenClasses {
    pixels: Vec<usize>,
    max_diff: Vec<i32>,
    max_other: i32,
}

/// Renders `s` (planar style darken, its receiver object 0) and the same scene with every
/// planar light's shadow set to none, and compares each floor pixel with the closed form of
/// docs/interface.md §6: its lit code scaled by planar_darken^k in linear, k the planar
/// lights whose shadow covers it in the reference (visibility < 0.5). Pixels on the
/// reference's discontinuities are skipped. Also checks the reference's own product,
/// d^k times its unshadowed value, and that no lit floor channel saturates (the clamp does
/// not commute with the multiply).
fn check_darken(s: &Scene) -> DarkenClasses {
    use senka::lighting::encode::{encode_channel, srgb_decode};
    let (d, encoding) = (s.render.planar_darken, s.render.encoding);
    let code = |v: f32| encode_channel(v, encoding) as i32;
    let decode = |c: u8| match encoding {
        Encoding::Srgb => srgb_decode(c as f32 / 255.0),
        Encoding::Linear => c as f32 / 255.0,
    };
    let planar: Vec<usize> = (0..s.lights.len())
        .filter(|&l| s.lights[l].shadow == ShadowTechnique::Planar)
        .collect();
    let mut unshadowed = s.clone();
    for &l in &planar {
        unshadowed.lights[l].shadow = ShadowTechnique::None;
    }
    let (dark, lit) = (render(s), render(&unshadowed));
    let reference = senka::reference::render(s);
    let lit_reference = senka::reference::render(&unshadowed);
    let mut c = DarkenClasses {
        pixels: vec![0; planar.len() + 1],
        max_diff: vec![0; planar.len() + 1],
        max_other: 0,
    };
    for i in 0..dark.pixels.len() {
        let Some(hit) = reference.hits[i].as_ref() else {
            continue;
        };
        if reference.discontinuity[i] {
            continue;
        }
        let diff = |expected: [i32; 3]| {
            (0..3)
                .map(|ch| (dark.pixels[i][ch] as i32 - expected[ch]).abs())
                .max()
                .unwrap()
        };
        if hit.object != 0 {
            c.max_other = c.max_other.max(diff(lit.pixels[i].map(|v| v as i32)));
            continue;
        }
        assert!(
            lit.pixels[i].iter().all(|&v| v < 255),
            "pixel {i}: the lit floor saturates ({:?})",
            lit.pixels[i]
        );
        let k = planar
            .iter()
            .filter(|&&l| reference.light_visibility[l][i] < 0.5)
            .count();
        let f = d.powi(k as i32);
        let expected = lit.pixels[i].map(|v| code(f * decode(v)));
        c.pixels[k] += 1;
        c.max_diff[k] = c.max_diff[k].max(diff(expected));
        let (r, r_lit) = (reference.color[i], lit_reference.color[i]);
        // One rounding per product: 1e-6 for one factor, 1e-5 for d^2 and more.
        let tolerance = if k <= 1 { 1e-6 } else { 1e-5 };
        assert!(
            (r - f * r_lit).abs().max_element() <= tolerance,
            "pixel {i}, k = {k}: reference {r}, d^k * unshadowed {}",
            f * r_lit
        );
    }
    c
}

/// D1 darken in a deferred frame: the shadow stage at 128 x 128 (about 2,300 triangles, over
/// DEFERRED_MIN_TRIANGLES_PER_PIXEL) with a planar point light and an unshadowed plain
/// directional light, planar_darken = 0.5, 1 sample. The frame writes a G-buffer, lights the
/// plain light in a step of its own before the darken multiply (not fused into the encode),
/// and a shadowed floor pixel is within 2/255 of encode(0.5 * decode(lit code)): the plain
/// light's share is darkened too. Lit floor and non-receivers within 1/255 of the unshadowed
/// frame; the image within 2/255 of the reference outside its mask.
#[test]
fn darken_in_a_deferred_frame_multiplies_the_plain_lights_too() {
    let mut s = planar_stage(128);
    s.render.planar_style = PlanarStyle::Darken;
    s.render.planar_darken = 0.5;
    s.lights.push(Light {
        intensity: Vec3::splat(0.45),
        ..stage_light("point", ShadowTechnique::Planar)
    });
    s.lights.push(Light {
        intensity: Vec3::splat(0.3),
        ..directional(Vec3::new(-0.4, -1.0, -0.3))
    });
    let triangles: usize = s.objects.iter().map(|o| o.mesh.indices.len() / 3).sum();
    assert!(
        triangles as f64 >= senka::config::DEFERRED_MIN_TRIANGLES_PER_PIXEL * 128.0 * 128.0,
        "{triangles} triangles: not a deferred frame"
    );
    let c = check_darken(&s);
    println!(
        "darken, deferred: {} lit floor px (max diff {}/255), {} shadowed (max diff from d * lit {}/255); \
         non-receivers {}/255",
        c.pixels[0], c.max_diff[0], c.pixels[1], c.max_diff[1], c.max_other
    );
    assert!(c.pixels[1] > 1000, "only {} shadowed floor px", c.pixels[1]);
    assert!(c.max_diff[1] <= 2, "shadowed: {}/255", c.max_diff[1]);
    assert!(
        c.max_diff[0] <= 1 && c.max_other <= 1,
        "{} {}",
        c.max_diff[0],
        c.max_other
    );
    let (gpu, _, _) = assert_matches_reference("planar darken, deferred", &s, 2, 14_000, 0.12);
    let steps = &gpu.stats.steps;
    println!("darken, deferred: steps {steps:?}");
    let at = |is: &dyn Fn(StepKind) -> bool| steps.iter().position(|&k| is(k));
    assert!(
        at(&|k| k == StepKind::DepthAmbient { gbuffer: true }).is_some(),
        "not deferred: {steps:?}"
    );
    // The plain lights' step (every light: the planar one is darkened afterwards).
    let (plain, darken) = (
        at(&|k| {
            matches!(
                k,
                StepKind::Lighting {
                    scene_light: None,
                    ..
                }
            )
        }),
        at(&|k| k == StepKind::DarkenPlanar { scene_light: 0 }),
    );
    assert!(
        plain.is_some() && darken.is_some() && plain < darken,
        "no plain lighting step before the darken step: {steps:?}"
    );
}

/// D1 darken with two planar point lights whose shadows overlap on the floor, d = 0.5: a
/// floor pixel in both shadows is within 2/255 of encode(0.25 * decode(lit code)), in one
/// within 2/255 of encode(0.5 * ...), in none within 1/255 of the unshadowed frame (both
/// lights' shadows set to none); at 1 sample (deferred, sRGB) and 4 (forward, linear), and
/// the image within 2/255 of the reference outside its mask.
#[test]
fn two_planar_lights_darken_their_overlap_twice() {
    for (msaa, encoding) in [(1, Encoding::Srgb), (4, Encoding::Linear)] {
        let mut s = planar_stage(128);
        s.render.msaa = msaa;
        s.render.encoding = encoding;
        s.render.planar_style = PlanarStyle::Darken;
        s.render.planar_darken = 0.5;
        for position in [Vec3::new(0.3, 2.1, 0.9), Vec3::new(-0.4, 2.4, 1.3)] {
            s.lights.push(Light {
                intensity: Vec3::splat(0.4),
                shadow: ShadowTechnique::Planar,
                ..point(position)
            });
        }
        let c = check_darken(&s);
        println!(
            "two planar lights, {msaa} sample(s), {encoding:?}: floor px in 0/1/2 shadows {:?}, \
             max diff from d^k * lit {:?}/255; non-receivers {}/255",
            c.pixels, c.max_diff, c.max_other
        );
        assert!(c.pixels[1] > 500 && c.pixels[2] > 500, "{:?}", c.pixels);
        assert!(c.max_diff[1] <= 2 && c.max_diff[2] <= 2, "{:?}", c.max_diff);
        assert!(
            c.max_diff[0] <= 1 && c.max_other <= 1,
            "{:?} {}",
            c.max_diff,
            c.max_other
        );
        let (gpu, _, _) = assert_matches_reference(
            &format!("two planar lights, darken, {msaa} sample(s), {encoding:?}"),
            &s,
            2,
            14_000,
            0.12,
        );
        let steps = &gpu.stats.steps;
        let first = StepKind::DepthAmbient { gbuffer: msaa == 1 };
        assert_eq!(steps.first(), Some(&first), "{steps:?}");
        for l in 0..2 {
            let darken = StepKind::DarkenPlanar { scene_light: l };
            assert!(steps.contains(&darken), "no {darken:?}: {steps:?}");
        }
    }
}

/// `planar_clip = false` (the lecture's failure without the stencil clip): the flattened
/// cube is depth-tested against the scene, lifted toward the camera, so its shadow still
/// matches the reference on the small receiver, and hangs over its edge onto the floor
/// half a unit below, exactly where the camera ray's point on the receiver's plane (y = 0)
/// sees the cube between it and the light (closed form: a ray against the cube's box).
#[test]
fn without_the_clip_the_shadow_hangs_over_the_receivers_edge() {
    let (mut s, floor, receiver) = small_receiver_stage();
    s.render.planar_clip = false;
    let (centre, half) = (Vec3::new(0.5, 1.0, 0.0), 0.25);
    let light = Vec3::new(-0.3, 3.0, 0.0);
    let mask = shadow_mask(&s, 0);
    let reference = senka::reference::render(&s);
    let a = agreement(&mask, &reference, 0, receiver);
    println!("unclipped, on the receiver: {a}");
    a.assert_agrees(0.995, "the lifted shadow on its receiver");

    // Off the receiver: the floor's pixels, each tested in closed form.
    let blocked = |q: Vec3| {
        // The segment q -> light against the cube's box (slabs).
        let d = light - q;
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        for k in 0..3 {
            let (lo, hi) = (centre[k] - half, centre[k] + half);
            if d[k].abs() < 1e-9 {
                if q[k] < lo || q[k] > hi {
                    return false;
                }
                continue;
            }
            let (a, b) = ((lo - q[k]) / d[k], (hi - q[k]) / d[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        t0 <= t1
    };
    let [mut expected, mut agree, mut floor_px] = [0usize; 3];
    for y in 0..128 {
        for x in 0..128 {
            let i = reference.index(x, y);
            if reference.discontinuity[i]
                || reference.hits[i].as_ref().is_none_or(|h| h.object != floor)
            {
                continue;
            }
            let dir =
                s.camera
                    .ray_direction(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5), 128, 128);
            let q = s.camera.position + dir * (-s.camera.position.y / dir.y);
            let shadowed = blocked(q);
            floor_px += 1;
            expected += shadowed as usize;
            agree += (shadowed == (mask.pixels[i][0] < 128)) as usize;
        }
    }
    let share = agree as f64 / floor_px as f64;
    println!("unclipped, off the receiver: {expected} of {floor_px} floor px expected in the overhang, {:.2}% agree", 100.0 * share);
    assert!(expected > 150, "the overhang covers {expected} px");
    assert!(share >= 0.99, "{:.2}% of floor px agree", 100.0 * share);
}

/// `planar_lift = false` (the lecture's z-fighting): the clipped shadow is depth-tested
/// against its own receiver's depth with no offset, and loses pixel by pixel. The lifted
/// default agrees to 99.5% from the same camera (`no_z_fighting_from_twenty_camera_positions`).
#[test]
fn without_the_lift_the_shadow_fights_its_receiver() {
    let mut s = planar_stage(96);
    s.lights.push(stage_light("point", ShadowTechnique::Planar));
    let reference = senka::reference::render(&s);
    let lifted = agreement(&shadow_mask(&s, 0), &reference, 0, 0);
    s.render.planar_lift = false;
    let fighting = agreement(&shadow_mask(&s, 0), &reference, 0, 0);
    println!("lifted: {lifted}\nunlifted: {fighting}");
    lifted.assert_agrees(0.995, "lifted");
    assert!(
        fighting.recall < 0.9,
        "without the lift {:.1}% of the shadow survives",
        100.0 * fighting.recall
    );
}
