//! D2 with a light of size: PCSS against the reference's truth, the unoccluded fraction of
//! the light's disc (src/reference/visibility.rs), compared as visibility (the shadow-mask
//! view) on the floor under two slabs floating at different heights.

use crate::common;

use common::scenes::*;
use common::shadows::shadow_mask;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::reference::Frame;
use senka::scene::*;

const SIZE: u32 = 128;
/// The light's height above the floor, and the slabs' heights: penumbra half-widths
/// R (d_r - d_b) / d_b of 0.5 * 1.2 / 3.8 = 0.16 and 0.5 * 2.5 / 2.5 = 0.5 world units.
const LIGHT_Y: f32 = 5.0;
const LOW: f32 = 1.2;
const HIGH: f32 = 2.5;
const RADIUS: f32 = 0.5;

/// Seen from high above (image x = world x, 11.6 world units across): a floor, a low slab
/// over x in [-2, -1] and a high one over x in [1, 2], lit from straight above them.
fn stage(kind: &str) -> Scene {
    let mut s = empty(SIZE, SIZE, camera(Vec3::new(0.0, 14.0, 0.0), Vec3::ZERO));
    let m = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(16.0)),
        Mat4::IDENTITY,
        m,
    );
    for (x, y) in [(-1.5, LOW), (1.5, HIGH)] {
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new(x, y, 0.0))
                * Mat4::from_scale(Vec3::new(1.0, 0.2, 1.6)),
            m,
        );
    }
    let position = Vec3::new(0.0, LIGHT_Y, 0.0);
    let mut l = match kind {
        "spot" => Light::new(LightKind::Spot {
            position,
            direction: Vec3::NEG_Y,
            cutoff_deg: 50.0,
            inner_deg: 50.0,
        }),
        _ => point(position),
    };
    l.radius = RADIUS;
    l.shadow_map_size = 1024;
    s.lights.push(l);
    s
}

fn with(s: &Scene, technique: ShadowTechnique, kernel: u32) -> Scene {
    let mut s = s.clone();
    s.lights[0].shadow = technique;
    s.lights[0].pcf_kernel = kernel;
    s
}

/// The floor's pixels lit from the front whose 3 x 3 neighbourhood is floor too (no slab
/// silhouette), with the truth's visibility.
fn floor_pixels(truth: &Frame) -> Vec<(usize, f32)> {
    let (w, h) = (truth.width as i32, truth.height as i32);
    let floor = |x: i32, y: i32| {
        x >= 0
            && y >= 0
            && x < w
            && y < h
            && truth.hits[(y * w + x) as usize]
                .as_ref()
                .is_some_and(|h| h.object == 0 && h.n_dot_l[0] > 0.0)
    };
    let mut out = vec![];
    for y in 0..h {
        for x in 0..w {
            if (-1..=1).all(|dy| (-1..=1).all(|dx| floor(x + dx, y + dy))) {
                let i = (y * w + x) as usize;
                out.push((i, truth.light_visibility[0][i]));
            }
        }
    }
    out
}

struct Figures {
    penumbra_px: usize,
    /// Mean |GPU - truth| over the truth's penumbra (visibility in (0.05, 0.95)).
    penumbra_error: f64,
    /// Share of the truth's lit (1) and umbra (0) pixels within 0.1 of it on the GPU.
    outside_agreement: f64,
}

fn figures(gpu: &senka::render::RenderOutput, truth: &Frame) -> Figures {
    let v = |i: usize| gpu.pixels[i][0] as f64 / 255.0;
    let pixels = floor_pixels(truth);
    let penumbra: Vec<_> = pixels.iter().filter(|p| p.1 > 0.05 && p.1 < 0.95).collect();
    let outside: Vec<_> = pixels.iter().filter(|p| p.1 == 0.0 || p.1 == 1.0).collect();
    let error = penumbra
        .iter()
        .map(|&&(i, t)| (v(i) - t as f64).abs())
        .sum::<f64>();
    let agree = outside
        .iter()
        .filter(|&&&(i, t)| (v(i) - t as f64).abs() <= 0.1)
        .count();
    Figures {
        penumbra_px: penumbra.len(),
        penumbra_error: error / penumbra.len().max(1) as f64,
        outside_agreement: agree as f64 / outside.len().max(1) as f64,
    }
}

/// Pixels of the centre row, over world x in [from, to], whose visibility (0..=1 per
/// pixel, `at`) lies in (0.05, 0.95): the width of the penumbra the row crosses there.
fn row_penumbra(truth: &Frame, from: f32, to: f32, at: impl Fn(usize) -> f64) -> usize {
    let row = SIZE / 2;
    (0..SIZE)
        .map(|x| (row * SIZE + x) as usize)
        .filter(|&i| {
            truth.hits[i]
                .as_ref()
                .is_some_and(|h| h.object == 0 && h.position.x > from && h.position.x < to)
        })
        .filter(|&i| (0.05..0.95).contains(&at(i)))
        .count()
}

/// Over the truth's penumbra PCSS is within 0.1 of it on average and at most half of hard
/// map's error; where the truth is lit or in umbra PCSS agrees (within 0.1) on >= 99% of the
/// pixels; the penumbra is wider under the high slab than under the low one.
#[test]
fn pcss_follows_the_disc_light_truth() {
    for kind in ["spot", "point"] {
        let base = stage(kind);
        let truth = senka::reference::render(&with(&base, ShadowTechnique::Pcss, 3));
        let map = figures(
            &shadow_mask(&with(&base, ShadowTechnique::Map, 1), 0),
            &truth,
        );
        let pcf = figures(
            &shadow_mask(&with(&base, ShadowTechnique::Pcf, 5), 0),
            &truth,
        );
        let gpu = shadow_mask(&with(&base, ShadowTechnique::Pcss, 3), 0);
        let pcss = figures(&gpu, &truth);
        println!(
            "{kind}: {} penumbra px; mean abs visibility error: map {:.3}, pcf 5 {:.3}, pcss {:.3}; lit/umbra within 0.1: map {:.2}%, pcf {:.2}%, pcss {:.2}%",
            pcss.penumbra_px,
            map.penumbra_error,
            pcf.penumbra_error,
            pcss.penumbra_error,
            100.0 * map.outside_agreement,
            100.0 * pcf.outside_agreement,
            100.0 * pcss.outside_agreement,
        );
        assert!(
            pcss.penumbra_px > 300,
            "{kind}: {} penumbra px",
            pcss.penumbra_px
        );
        assert!(
            pcss.penumbra_error <= 0.1,
            "{kind}: pcss error {:.3}",
            pcss.penumbra_error
        );
        assert!(
            pcss.penumbra_error * 2.0 <= map.penumbra_error,
            "{kind}: pcss {:.3} vs map {:.3}",
            pcss.penumbra_error,
            map.penumbra_error
        );
        assert!(
            pcss.outside_agreement >= 0.99,
            "{kind}: lit and umbra agree on {:.2}%",
            100.0 * pcss.outside_agreement
        );

        // The outer edges of the two shadows on the centre row: the low slab's near
        // x = -2 * 5 / 3.8 = -2.6, the high one's near x = 2 * 5 / 2.5 = 4.
        let gpu_v = |i: usize| gpu.pixels[i][0] as f64 / 255.0;
        let truth_v = |i: usize| truth.light_visibility[0][i] as f64;
        let (low, high) = (
            row_penumbra(&truth, -3.5, -2.25, gpu_v),
            row_penumbra(&truth, 2.6, 5.0, gpu_v),
        );
        let (low_t, high_t) = (
            row_penumbra(&truth, -3.5, -2.25, truth_v),
            row_penumbra(&truth, 2.6, 5.0, truth_v),
        );
        println!("{kind}: penumbra across the row: low slab {low} px (truth {low_t}), high slab {high} px (truth {high_t})");
        assert!(
            low >= 1 && high >= 2 * low,
            "{kind}: low {low} px, high {high} px"
        );
    }
}

/// Where a point light's penumbra crosses a cube-map seam, PCSS's taps pick their own face
/// and stay as close to the truth as anywhere: with the light over x = -0.8 the high slab's
/// outer penumbra (around x = 4.8) straddles the seam of the -Y and +X faces at x = 4.2.
#[test]
fn pcss_penumbrae_cross_cube_seams() {
    let mut base = stage("point");
    base.lights[0].kind = LightKind::Point {
        position: Vec3::new(-0.8, LIGHT_Y, 0.0),
    };
    let truth = senka::reference::render(&with(&base, ShadowTechnique::Pcss, 3));
    let gpu = shadow_mask(&with(&base, ShadowTechnique::Pcss, 3), 0);
    let seam: Vec<(usize, f32)> = floor_pixels(&truth)
        .into_iter()
        .filter(|&(i, t)| {
            let x = truth.hits[i].as_ref().unwrap().position.x;
            (x - 4.2).abs() < 0.4 && t > 0.05 && t < 0.95
        })
        .collect();
    let error = seam
        .iter()
        .map(|&(i, t)| (gpu.pixels[i][0] as f64 / 255.0 - t as f64).abs())
        .sum::<f64>()
        / seam.len().max(1) as f64;
    println!(
        "seam: {} penumbra px within 0.4 of it, mean abs error {error:.3}",
        seam.len()
    );
    assert!(seam.len() > 20, "{} px", seam.len());
    assert!(error <= 0.1, "mean abs error {error:.3} at the seam");
}

/// A directional light of angular size: the orthographic form of the penumbra.
#[test]
fn directional_pcss_follows_the_cone_truth() {
    let mut base = stage("spot");
    let mut l = directional(Vec3::new(0.15, -1.0, 0.1));
    l.angular_radius_deg = 12.0;
    l.shadow_map_size = 1024;
    base.lights = vec![l];
    let truth = senka::reference::render(&with(&base, ShadowTechnique::Pcss, 3));
    let map = figures(
        &shadow_mask(&with(&base, ShadowTechnique::Map, 1), 0),
        &truth,
    );
    let pcss = figures(
        &shadow_mask(&with(&base, ShadowTechnique::Pcss, 3), 0),
        &truth,
    );
    println!(
        "directional: {} penumbra px; error map {:.3}, pcss {:.3}; lit/umbra within 0.1: {:.2}%",
        pcss.penumbra_px,
        map.penumbra_error,
        pcss.penumbra_error,
        100.0 * pcss.outside_agreement
    );
    assert!(pcss.penumbra_px > 200, "{} px", pcss.penumbra_px);
    assert!(pcss.penumbra_error <= 0.1 && pcss.penumbra_error * 2.0 <= map.penumbra_error);
    assert!(pcss.outside_agreement >= 0.99);
}

/// radius 0 is hard map exactly; the per-light knobs act on pcss as on map and pcf.
#[test]
fn pcss_of_a_point_source_is_map_and_honours_the_bias() {
    let mut base = stage("spot");
    base.lights[0].radius = 0.0;
    let hard = shadow_mask(&with(&base, ShadowTechnique::Map, 1), 0);
    assert_eq!(
        shadow_mask(&with(&base, ShadowTechnique::Pcss, 3), 0).pixels,
        hard.pixels
    );
    assert!(hard.pixels.iter().any(|p| p[0] == 0));

    let soft = with(&stage("spot"), ShadowTechnique::Pcss, 3);
    let shadowed = |s: &Scene| {
        shadow_mask(s, 0)
            .pixels
            .iter()
            .filter(|p| p[0] < 128)
            .count()
    };
    let default = shadowed(&soft);
    let mut knobs = soft.clone();
    knobs.lights[0].shadow_bias = 1.0;
    // The slabs' faces turned from the light are dark whatever the map says.
    let slabs_away = shadowed(&with(&base, ShadowTechnique::None, 1));
    assert_eq!(
        shadowed(&knobs),
        slabs_away,
        "a bias of the whole depth range shadows nothing"
    );
    knobs.lights[0].shadow_bias = 0.0;
    knobs.lights[0].normal_offset = 30.0;
    let offset = shadowed(&knobs);
    println!("pcss shadowed: default {default} px, normal_offset 30: {offset} px");
    assert_ne!(
        offset, default,
        "30 more texels of normal offset move the lookups"
    );
}
