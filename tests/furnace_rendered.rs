//! The furnace on the GPU: what the ash backend renders, integrated. A plane (normal +y) is
//! lit by 128 directional lights that tile the hemisphere, one at the midpoint of each
//! cell of 8 equal steps in (N.L)^2 by 16 in the azimuth, where N.L d omega is uniform
//! (each cell holds pi / 128 of it). Light k's intensity SCALE / (128 N.L_k) makes the
//! pixel SCALE times the quadrature of the directional albedo, integral of f_r (N.L)
//! d omega, seen from the camera's angle (docs/interface.md section 6, docs/lecture.md L11).
//! For each microfacet model, at roughnesses whose lobes 128 directions resolve:
//! - the white-furnace material (k_d = 1, f0 = 0.04, roughness 0.5, where the uncoupled
//!   sum reflects 1.036 head-on) reflects at most 1 + the
//!   quadrature's error, and a perfect conductor (k_d = 0, f0 = 1, roughness 1, where one
//!   bounce keeps 0.52 to 0.66) keeps at least 0.97
//!   less it; the error is the 128-light sum's distance from the same quadrature at
//!   64 x 128 cells, on the CPU, plus the pixel's rounding;
//! - the pixel is the 128-light sum of the reference's f_r within a code;
//! - negative control: the lecture's uncoupled sum, summed over the same lights, fails the
//!   bounds and lies more than 2 codes from the pixel.
//!
//! tests/furnace.rs integrates the same f_r finely, on the CPU, over a wider grid.

use crate::common;

use common::scenes::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::lighting::brdf::{f_r, f_r_uncoupled};
use senka::scene::*;
use std::f32::consts::PI;

const SIZE: u32 = 9;
const CENTRE: u32 = SIZE / 2;
/// What an albedo of 1 encodes to (204 codes): headroom up to 1.25.
const SCALE: f32 = 0.8;
const STEPS: (usize, usize) = (8, 16);

/// The light directions (toward the light) of a `(mu2, phi)` cell grid, with N.L.
fn cells((u, p): (usize, usize)) -> Vec<(Vec3, f32)> {
    let mut out = vec![];
    for i in 0..u {
        let mu = ((i as f32 + 0.5) / u as f32).sqrt();
        let s = (1.0 - mu * mu).sqrt();
        for j in 0..p {
            let phi = 2.0 * PI * (j as f32 + 0.5) / p as f32;
            out.push((Vec3::new(s * phi.cos(), mu, s * phi.sin()), mu));
        }
    }
    out
}

/// The quadrature of the albedo of `f` seen from `v`: pi / cells times the sum of f_r.
fn quadrature(
    f: fn(&Material, Vec3, Vec3, Vec3) -> Vec3,
    m: &Material,
    v: Vec3,
    steps: (usize, usize),
) -> f64 {
    let dirs = cells(steps);
    let sum: f64 = dirs
        .iter()
        .map(|&(l, _)| f(m, Vec3::Y, l, v).x as f64)
        .sum();
    sum * std::f64::consts::PI / dirs.len() as f64
}

fn scene(m: &Material, view_deg: f32) -> Scene {
    let t = view_deg.to_radians();
    let eye = 4.0 * Vec3::new(t.sin(), t.cos(), 0.0);
    let mut s = empty(SIZE, SIZE, camera(eye, Vec3::ZERO));
    let index = add_material(&mut s, m.clone());
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(40.0)),
        Mat4::IDENTITY,
        index,
    );
    let n = (STEPS.0 * STEPS.1) as f32;
    for (l, mu) in cells(STEPS) {
        let mut light = directional(-l);
        light.intensity = Vec3::splat(SCALE / (n * mu));
        s.lights.push(light);
    }
    s
}

#[test]
fn the_rendered_microfacet_models_conserve_energy() {
    let mut checked = 0;
    for brdf in [Brdf::CookTorrance, Brdf::TorranceSparrow] {
        for (kd, f0, roughness) in [(1.0, 0.04, 0.5), (0.0, 1.0, 1.0)] {
            let m = Material {
                brdf,
                kd: Vec3::splat(kd),
                ka: Vec3::ZERO,
                f0: Vec3::splat(f0),
                roughness,
                ..Material::default()
            };
            for view_deg in [0.0f32, 60.0] {
                let s = scene(&m, view_deg);
                let v = s.camera.position.normalize();
                let gpu = common::pixel(&common::render(&s), CENTRE, CENTRE)[0] as f64;
                let albedo = gpu / (255.0 * SCALE as f64);
                let coarse = quadrature(f_r, &m, v, STEPS);
                let fine = quadrature(f_r, &m, v, (64, 128));
                // The quadrature's error and the pixel's rounding, as albedo.
                let error = (coarse - fine).abs() + 0.5 / (255.0 * SCALE as f64);
                let uncoupled = quadrature(f_r_uncoupled, &m, v, STEPS);
                let what = format!("{brdf:?} k_d {kd} f0 {f0} r {roughness} viewer {view_deg} deg");
                println!(
                    "{what}: gpu {gpu} = albedo {albedo:.4}; 128 lights {coarse:.4}, \
                     fine {fine:.4}, uncoupled {uncoupled:.4}"
                );
                let code = |a: f64| 255.0 * SCALE as f64 * a;
                assert!(
                    (gpu - code(coarse)).abs() <= 1.0,
                    "{what}: the pixel {gpu} is not the reference's sum {:.2}",
                    code(coarse)
                );
                assert!(
                    (gpu - code(uncoupled)).abs() > 2.0,
                    "{what}: the pixel cannot tell the model from the uncoupled sum"
                );
                match kd > 0.0 {
                    true => {
                        assert!(albedo <= 1.0 + error, "{what}: albedo {albedo} > 1");
                        assert!(uncoupled > 1.0 + error, "{what}: {uncoupled}");
                    }
                    false => {
                        assert!(albedo >= 0.97 - error, "{what}: albedo {albedo} < 0.97");
                        assert!(uncoupled < 0.97 - error, "{what}: {uncoupled}");
                    }
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 8);
}
