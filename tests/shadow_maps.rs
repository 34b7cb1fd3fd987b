//! D2: shadow maps, hard and PCF, for every light kind, against the reference's shadow rays.

use crate::common;

use common::scenes::*;
use common::shadows::{agreement, shadow_mask};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

const KINDS: [&str; 3] = ["directional", "spot", "point"];

/// Hard shadows: precision and recall of the shadowed class >= 99%, no acne on the lit
/// floor, no peter-panning gap wider than 2 pixels where the cube meets the floor.
#[test]
fn hard_shadow_maps_agree_with_shadow_rays() {
    for kind in KINDS {
        let mut s = shadow_stage(192, false);
        s.lights.push(stage_light(kind, ShadowTechnique::Map));
        let gpu = shadow_mask(&s, 0);
        let reference = senka::reference::render(&s);
        let a = agreement(&gpu, &reference, 0, 0);
        println!("map, {kind}: {a}");
        a.assert_covers(0.15, kind);
        a.assert_agrees(0.99, kind);
        // Measured: the mask covers 6.1% / 6.8% / 5.2% of the floor (directional / spot / point).
        a.assert_masked_at_most(0.09, kind);

        // Acne: no shadowed pixel where the reference says lit and N.L > 0.2.
        let mut acne = 0;
        for (i, hit) in reference.hits.iter().enumerate() {
            let Some(h) = hit else { continue };
            if !reference.discontinuity[i]
                && reference.light_visibility[0][i] > 0.5
                && h.n_dot_l[0] > 0.2
                && gpu.pixels[i][0] < 128
            {
                acne += 1;
            }
        }
        assert_eq!(acne, 0, "{kind}: {acne} acne pixels");
        let gap = contact_gap(&gpu, &reference, 0, 1);
        println!("map, {kind}: widest contact gap {gap} px");
        assert!(
            gap <= 2,
            "{kind}: peter-panning gap of {gap} px at the cube's contact"
        );
    }
}

/// The widest run of floor pixels next to the cube that the reference shadows and the GPU
/// lights (walking away from the cube along rows and columns).
fn contact_gap(
    gpu: &senka::render::RenderOutput,
    reference: &senka::reference::Frame,
    receiver: usize,
    caster: usize,
) -> usize {
    let (w, h) = (gpu.width as i32, gpu.height as i32);
    let object = |x: i32, y: i32| {
        reference.hits[(y * w + x) as usize]
            .as_ref()
            .map(|h| h.object)
    };
    let missed = |x: i32, y: i32| {
        let i = (y * w + x) as usize;
        object(x, y) == Some(receiver)
            && reference.light_visibility[0][i] < 0.5
            && gpu.pixels[i][0] >= 128
    };
    let mut widest = 0;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            if object(x, y) != Some(caster) {
                continue;
            }
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (mut px, mut py, mut run) = (x + dx, y + dy, 0);
                while px >= 0 && py >= 0 && px < w && py < h && missed(px, py) {
                    run += 1;
                    px += dx;
                    py += dy;
                }
                widest = widest.max(run);
            }
        }
    }
    widest
}

/// PCF: across a straight shadow edge the visibility rises monotonically, the penumbra is
/// wider for a wider kernel, and far from the edge it equals the hard result.
#[test]
fn pcf_penumbra_is_monotone_and_grows_with_the_kernel() {
    // Seen from straight above (image x = world x): a slab over x < 0 at height 0.8, lit
    // along (1, -1, 0), throws a straight shadow edge across the floor at x = 0.8.
    let size = 160;
    let mut s = empty(size, size, camera(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO));
    s.ambient = Vec3::splat(0.2);
    let m = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(8.0)),
        Mat4::IDENTITY,
        m,
    );
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(-2.0, 0.8, 0.0))
            * Mat4::from_scale(Vec3::new(4.0, 0.1, 8.0)),
        m,
    );
    let reference = senka::reference::render(&s);
    // The floor pixels of the centre row right of the slab: x from about 0.1 to 2.
    let row = size / 2;
    let columns: Vec<u32> = (0..size)
        .filter(|&x| {
            reference.hits[(row * size + x) as usize]
                .as_ref()
                .is_some_and(|h| h.object == 0 && h.position.x > 0.1)
        })
        .collect();
    assert!(columns.len() > 60);
    let mut widths = vec![];
    let mut hard: Option<Vec<u8>> = None;
    for (technique, kernel) in [
        (ShadowTechnique::Map, 1),
        (ShadowTechnique::Pcf, 3),
        (ShadowTechnique::Pcf, 7),
    ] {
        let mut l = directional(Vec3::new(1.0, -1.0, 0.0));
        l.shadow = technique;
        l.pcf_kernel = kernel;
        l.shadow_map_size = 256;
        let mut s = s.clone();
        s.lights = vec![l];
        let gpu = shadow_mask(&s, 0);
        let profile: Vec<u8> = columns
            .iter()
            .map(|&x| gpu.pixels[(row * size + x) as usize][0])
            .collect();
        for pair in profile.windows(2) {
            assert!(
                pair[1] as i32 >= pair[0] as i32 - 1,
                "{technique:?} {kernel}: not monotone across the edge: {profile:?}"
            );
        }
        let penumbra = profile.iter().filter(|v| **v > 4 && **v < 251).count();
        println!("{technique:?} kernel {kernel}: penumbra {penumbra} px: {profile:?}");
        assert!(
            profile[0] < 5 && *profile.last().unwrap() > 250,
            "{technique:?} {kernel}: shadowed at x = 0.1, lit at x = 2"
        );
        widths.push(penumbra);
        match &hard {
            None => hard = Some(profile),
            Some(h) => {
                let edge = h.iter().position(|v| *v > 128).unwrap();
                for i in (0..profile.len()).filter(|&i| i + 20 < edge || i > edge + 20) {
                    assert_eq!(
                        profile[i], h[i],
                        "{technique:?} {kernel}: far from the edge, sample {i}"
                    );
                }
            }
        }
    }
    assert!(
        widths[1] > widths[0] && widths[2] > widths[1],
        "penumbra widths {widths:?} must grow with the kernel"
    );
}

/// The lecture's aliasing figure: with the camera much closer than the light, a 256 map
/// shows stair steps along the shadow edge that a 2048 map reduces.
#[test]
fn larger_maps_reduce_shadow_aliasing() {
    let mut errors = vec![];
    for size in [256, 2048] {
        let mut s = empty(
            128,
            128,
            camera(Vec3::new(0.3, 0.8, 1.2), Vec3::new(0.0, 0.0, 0.0)),
        );
        s.ambient = Vec3::splat(0.2);
        let m = add_material(&mut s, lambert(0.7, 0.5));
        add_object(
            &mut s,
            primitives::plane(Vec2::splat(40.0)),
            Mat4::IDENTITY,
            m,
        );
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new(-0.3, 0.5, -0.5)) * Mat4::from_rotation_y(0.3),
            m,
        );
        let mut l = Light::new(LightKind::Spot {
            position: Vec3::new(-6.0, 12.0, -6.0),
            direction: Vec3::new(0.45, -0.8, 0.4).normalize(),
            cutoff_deg: 20.0,
            inner_deg: 20.0,
        });
        l.shadow = ShadowTechnique::Map;
        l.shadow_map_size = size;
        s.lights.push(l);
        let gpu = shadow_mask(&s, 0);
        let reference = senka::reference::render(&s);
        let a = agreement(&gpu, &reference, 0, 0);
        // Edge error: misclassified floor pixels (the mask keeps only one pixel of slack).
        let err = a.false_shadow + a.missed_shadow;
        println!("map {size}: {err} misclassified floor px; {a}");
        // Measured: 6.0% of the floor masked (both sizes).
        a.assert_masked_at_most(0.08, &format!("map {size}"));
        errors.push(err);
    }
    assert!(
        errors[0] > 20,
        "a 256 map aliases visibly: {} px",
        errors[0]
    );
    assert!(
        errors[1] * 3 <= errors[0],
        "a 2048 map must cut the edge error: {errors:?}"
    );
}

/// The per-light knobs (docs/interface.md): zero is the built-in default exactly; a
/// `shadow_bias` of the whole depth range lights every surface (nothing compares behind
/// the map); a larger `normal_offset` moves the lookups off the surfaces and changes the
/// shadowed area. Counted on the floor's pixels.
#[test]
fn per_light_shadow_bias_and_normal_offset() {
    let mut s = shadow_stage(128, false);
    s.lights.push(stage_light("spot", ShadowTechnique::Map));
    // The floor's pixels: it faces the light everywhere (the cube's far faces are in
    // their own shadow whatever the map says).
    let surface: Vec<bool> = senka::reference::render(&s)
        .hits
        .iter()
        .map(|h| h.as_ref().is_some_and(|h| h.object == 0))
        .collect();
    let shadowed = |s: &Scene| {
        let mask = shadow_mask(s, 0);
        mask.pixels
            .iter()
            .zip(&surface)
            .filter(|(p, &on)| on && p[0] < 128)
            .count()
    };
    let default = shadowed(&s);
    assert!(default > 500, "the stage's spot shadows {default} px");
    let mut knobs = s.clone();
    knobs.lights[0].shadow_bias = 0.0;
    knobs.lights[0].normal_offset = 0.0;
    assert_eq!(shadow_mask(&knobs, 0).pixels, shadow_mask(&s, 0).pixels);
    knobs.lights[0].shadow_bias = 1.0;
    assert_eq!(
        shadowed(&knobs),
        0,
        "a bias of the whole depth range shadows nothing"
    );
    knobs.lights[0].shadow_bias = 0.0;
    knobs.lights[0].normal_offset = 30.0;
    let offset = shadowed(&knobs);
    println!("shadowed: default {default} px, normal_offset 30: {offset} px");
    // The offset scales with sin(N, L): the spot shines on the floor from nearly above,
    // so 30 texels move the shadow's rim by a few pixels (measured: 2,009 -> 1,917 px).
    assert!(
        offset.abs_diff(default) * 50 > default,
        "30 more texels of normal offset move the lookups: {offset} vs {default} px"
    );
}

/// PCF of a point light across a cube-map seam: a tap beyond its face's rim reads the face
/// the receiver-plane point under it lies in, so a penumbra next to a seam is as wide as
/// one inside a face (on the floor below the light the texel's footprint is the same on
/// both sides of the seam). Clamped to the face, the taps past the seam repeat its edge
/// texels and the penumbra is cut off there.
#[test]
fn pcf_crosses_cube_map_seams() {
    // From high above (image x = world x): a light at height 5 over x = 0, whose -Y and +X
    // faces meet on the floor at x = 5; a high slab whose shadow's outer edge falls at
    // x = 2.45 * 5 / 2.5 = 4.9, just inside the seam, and a low one whose edge falls at
    // x = -2 * 5 / 3.8 = -2.6, inside the -Y face.
    let size = 128;
    let mut s = empty(size, size, camera(Vec3::new(0.0, 14.0, 0.0), Vec3::ZERO));
    let m = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(16.0)),
        Mat4::IDENTITY,
        m,
    );
    for (from, to, y) in [(-2.0, -1.0, 1.2), (1.0, 2.45, 2.5)] {
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new((from + to) / 2.0, y, 0.0))
                * Mat4::from_scale(Vec3::new(to - from, 0.2, 1.6)),
            m,
        );
    }
    let mut l = point(Vec3::new(0.0, 5.0, 0.0));
    l.shadow = ShadowTechnique::Pcf;
    l.pcf_kernel = 9;
    l.shadow_map_size = 128;
    s.lights.push(l);
    let reference = senka::reference::render(&s);
    let gpu = shadow_mask(&s, 0);
    // Penumbra pixels (4..=250) of the centre row over world x in [from, to].
    let row = size / 2;
    let width = |from: f32, to: f32| {
        (0..size)
            .map(|x| (row * size + x) as usize)
            .filter(|&i| {
                reference.hits[i]
                    .as_ref()
                    .is_some_and(|h| h.object == 0 && h.position.x > from && h.position.x < to)
            })
            .filter(|&i| (5..=250).contains(&gpu.pixels[i][0]))
            .count()
    };
    let (inside, seam) = (width(-3.6, -2.2), width(4.2, 5.6));
    println!("pcf 9 penumbra: inside the -Y face {inside} px, at the seam {seam} px");
    assert!(inside >= 6, "{inside} px");
    assert!(
        seam * 4 >= inside * 3,
        "the penumbra at the seam ({seam} px) is cut short of the one inside the face ({inside} px)"
    );
}
