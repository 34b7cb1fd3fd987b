//! The soft-shadow truth of `pcss` lights (visibility.rs): the unoccluded fraction of the
//! light's disc by stratified shadow rays.

use super::*;
use crate::config::REFERENCE_PCSS_STRATA;

/// A floor, and a thin slab over x < 0 at height 2 whose straight edge runs along z.
fn half_plane_stage(light: Light) -> Scene {
    let objects = vec![
        object(primitives::plane(Vec2::splat(16.0)), Mat4::IDENTITY, 0),
        object(
            primitives::cube(),
            Mat4::from_translation(Vec3::new(-4.0, 2.0, 0.0))
                * Mat4::from_scale(Vec3::new(8.0, 0.02, 8.0)),
            0,
        ),
    ];
    scene(
        32,
        camera(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO),
        objects,
        vec![lambert(0.7, 1.0)],
        vec![light],
    )
}

fn pcss_point(radius: f32) -> Light {
    Light {
        radius,
        ..point(Vec3::new(0.0, 4.0, 0.0), ShadowTechnique::Pcss)
    }
}

/// Blocked fraction of a disc of radius `r` on the side dx < h of a straight chord.
fn blocked_fraction(h: f32, r: f32) -> f32 {
    let h = (h / r).clamp(-1.0, 1.0);
    // The segment beyond the chord (dx > h) has area acos(h) - h sqrt(1 - h^2) (unit disc).
    1.0 - (h.acos() - h * (1.0 - h * h).sqrt()) / std::f32::consts::PI
}

/// One point's error is at most the strata the edge crosses (about 2N of N^2); the mean over
/// points with their own jitter is far closer.
#[test]
fn a_half_covered_disc_sees_half_the_light() {
    let s = half_plane_stage(pcss_point(0.5));
    let r = Reference::new(&s);
    let l = &s.lights[0];
    let n = REFERENCE_PCSS_STRATA as f32;
    let points: Vec<f32> = (0..32).map(|k| -0.5 + k as f32 / 31.0).collect();
    let mut sum = 0.0;
    for &z in &points {
        let (v, penumbra) = r.light_visibility(Vec3::new(0.0, 0.0, z), Vec3::Y, l);
        assert!((v - 0.5).abs() <= 2.0 / n, "at z = {z}: {v}");
        assert!(penumbra);
        sum += v;
    }
    let mean = sum / points.len() as f32;
    println!("half-covered disc: mean visibility {mean}");
    assert!((mean - 0.5).abs() < 0.02, "mean {mean}");

    // Across the penumbra: a ray from (x0, 0, z) to the disc point (dx, 4, dz) crosses the
    // slab's height halfway, at x = (x0 + dx) / 2, so it is blocked where dx < -x0 (the
    // disc, facing the point, is tilted by at most 4 degrees here: 0.3% of its width).
    for x0 in [-0.4f32, -0.2, 0.1, 0.3] {
        let mean = points
            .iter()
            .map(|&z| r.light_visibility(Vec3::new(x0, 0.0, z), Vec3::Y, l).0)
            .sum::<f32>()
            / points.len() as f32;
        let want = 1.0 - blocked_fraction(-x0, 0.5);
        println!("x0 = {x0}: mean visibility {mean}, disc fraction {want}");
        assert!((mean - want).abs() < 0.03, "x0 = {x0}: {mean} vs {want}");
    }
}

#[test]
fn umbra_is_dark_and_open_floor_is_lit() {
    let s = half_plane_stage(pcss_point(0.5));
    let r = Reference::new(&s);
    let l = &s.lights[0];
    // Every ray from x0 = -1.5 crosses the slab at x <= (-1.5 + 0.5) / 2 < 0.
    assert_eq!(
        r.light_visibility(Vec3::new(-1.5, 0.0, 0.2), Vec3::Y, l),
        (0.0, false)
    );
    assert_eq!(
        r.light_visibility(Vec3::new(1.5, 0.0, 0.2), Vec3::Y, l),
        (1.0, false)
    );
    // Within the mask's margin (1.5 radii) of the penumbra: full, but reported as penumbra.
    let (v, margin) = r.light_visibility(Vec3::new(-0.6, 0.0, 0.2), Vec3::Y, l);
    assert_eq!((v, margin), (0.0, true));
}

#[test]
fn a_directional_disc_is_half_covered_at_the_edge_below_it() {
    let mut l = directional(Vec3::NEG_Y, 1.0);
    l.shadow = ShadowTechnique::Pcss;
    l.angular_radius_deg = 5.0;
    let s = half_plane_stage(l);
    let r = Reference::new(&s);
    let mean = (0..32)
        .map(|k| {
            let p = Vec3::new(0.0, 0.0, -0.5 + k as f32 / 31.0);
            r.light_visibility(p, Vec3::Y, &s.lights[0]).0
        })
        .sum::<f32>()
        / 32.0;
    assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
    // The penumbra is 2 * 2 tan(5 deg) = 0.35 wide at the slab's height 2 above the floor.
    let l = &s.lights[0];
    assert_eq!(
        r.light_visibility(Vec3::new(-0.2, 0.0, 0.0), Vec3::Y, l).0,
        0.0
    );
    assert_eq!(
        r.light_visibility(Vec3::new(0.2, 0.0, 0.0), Vec3::Y, l).0,
        1.0
    );
}

/// radius 0 is the point source: the very frame of hard `map`.
#[test]
fn radius_zero_is_the_hard_shadow_ray() {
    let soft = half_plane_stage(pcss_point(0.0));
    let mut hard = soft.clone();
    hard.lights[0].shadow = ShadowTechnique::Map;
    let (a, b) = (render(&soft), render(&hard));
    assert_eq!(a.light_visibility, b.light_visibility);
    assert_eq!(a.color, b.color);
    assert_eq!(a.discontinuity, b.discontinuity);
    assert!(a.light_visibility[0].contains(&0.0));
    // With a radius, the same frame has a penumbra: visibility strictly between 0 and 1.
    let wide = render(&half_plane_stage(pcss_point(0.5)));
    assert!(wide.light_visibility[0].iter().any(|&v| v > 0.1 && v < 0.9));
    // The penumbra is masked, and so is every pixel next to it.
    let w = wide.width as usize;
    for (i, &v) in wide.light_visibility[0].iter().enumerate() {
        if v > 0.0 && v < 1.0 {
            let (x, y) = (i % w, i / w);
            for ny in y.saturating_sub(1)..(y + 2).min(w) {
                for nx in x.saturating_sub(1)..(x + 2).min(w) {
                    assert!(
                        wide.discontinuity[ny * w + nx],
                        "({nx}, {ny}) by ({x}, {y})"
                    );
                }
            }
        }
    }
}

/// A render is the same every time: the jitter is a fixed hash, not a random source.
#[test]
fn soft_renders_are_reproducible() {
    let s = half_plane_stage(pcss_point(0.5));
    assert_eq!(render(&s).light_visibility, render(&s).light_visibility);
}
