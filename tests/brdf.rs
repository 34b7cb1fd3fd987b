//! CPU checks of `senka::lighting::brdf` against the properties the lecture's models must
//! have: reciprocity, normalised normal distributions, Oren-Nayar's Lambert limit, and the
//! lecture's own L2 / L8 formulas. Energy conservation (the furnace) is tests/furnace.rs.
//! All integrals are fixed quadratures (no random sampling), accumulated in f64.

use crate::quadrature;

use glam::{DVec3, Vec3};
use quadrature::{integrate_theta, Frame};
use senka::lighting::brdf::{
    beckmann_d, f_r, f_r_uncoupled, ggx_d, microfacet_alpha, reflectance_term, schlick_weight,
};
use senka::scene::{Brdf, Material};
use std::f64::consts::PI;

fn material(brdf: Brdf, roughness: f32) -> Material {
    Material {
        brdf,
        roughness,
        kd: Vec3::new(0.8, 0.5, 0.2),
        ks: Vec3::ZERO,
        f0: Vec3::new(0.04, 0.5, 0.9),
        ..Material::default()
    }
}

/// (theta_i, phi_i, theta_o, phi_o) in degrees: near and far from the mirror direction,
/// grazing, normal incidence, the same direction twice.
const PAIRS: &[(f32, f32, f32, f32)] = &[
    (10.0, 0.0, 70.0, 180.0),
    (30.0, 20.0, 45.0, 200.0),
    (60.0, 90.0, 15.0, 300.0),
    (80.0, 0.0, 80.0, 180.0),
    (5.0, 10.0, 85.0, 45.0),
    (0.0, 0.0, 60.0, 0.0),
    (40.0, 30.0, 40.0, 30.0),
    (35.0, 0.0, 35.0, 180.0),
];

#[test]
fn helmholtz_reciprocity() {
    let f = Frame::tilted();
    let mut checked = 0;
    for brdf in [
        Brdf::Lambert,
        Brdf::CookTorrance,
        Brdf::TorranceSparrow,
        Brdf::OrenNayar,
    ] {
        for roughness in [0.0, 0.1, 0.3, 0.6, 1.0] {
            let m = material(brdf, roughness);
            for &(ti, pi, to, po) in PAIRS {
                let (l, v) = (f.dir(ti, pi), f.dir(to, po));
                for f_r in [f_r, f_r_uncoupled] {
                    let (a, b) = (f_r(&m, f.n, l, v), f_r(&m, f.n, v, l));
                    let scale = a.abs().max_element().max(1.0);
                    assert!(
                        (a - b).abs().max_element() <= 1e-5 * scale,
                        "{brdf:?} roughness {roughness} at {:?}: {a} vs {b}",
                        (ti, pi, to, po)
                    );
                    assert!(a.min_element() >= 0.0 && a.is_finite(), "{brdf:?}: {a}");
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 2 * 4 * 5 * PAIRS.len());
    // The check has teeth: a diffuse part weighted by the view direction alone (1 - F(N.V)),
    // the usual non-reciprocal shortcut, fails it.
    let m = material(Brdf::CookTorrance, 0.5);
    // f(l, v) with the weight on v alone.
    let view_weighted =
        |_l: Vec3, v: Vec3| m.kd / std::f32::consts::PI * (1.0 - schlick_weight(f.n.dot(v)));
    let (l, v) = (f.dir(10.0, 0.0), f.dir(70.0, 180.0));
    assert!(
        (view_weighted(l, v) - view_weighted(v, l))
            .abs()
            .max_element()
            > 1e-3
    );
}

#[test]
fn normal_distributions_integrate_to_one() {
    for roughness in [0.1f32, 0.5, 1.0] {
        let alpha = microfacet_alpha(roughness);
        for (name, d) in [
            ("GGX", ggx_d as fn(f32, f32) -> f32),
            ("Beckmann", beckmann_d),
        ] {
            // integral of D(h) (N.h) d omega_h = 2 pi integral of D(cos t) cos t sin t dt.
            let total = 2.0
                * PI
                * integrate_theta(alpha as f64, 4096, |t| {
                    DVec3::splat(d(t.cos() as f32, alpha) as f64 * t.cos() * t.sin())
                })
                .x;
            println!("{name} roughness {roughness}: {total:.6}");
            assert!(
                (total - 1.0).abs() < 0.01,
                "{name} at roughness {roughness} (alpha {alpha}) integrates to {total}"
            );
        }
    }
    // The check has teeth: a D off by a factor would fail it.
    let half = 2.0
        * PI
        * integrate_theta(0.25, 4096, |t| {
            DVec3::splat(0.5 * ggx_d(t.cos() as f32, 0.25) as f64 * t.cos() * t.sin())
        })
        .x;
    assert!((half - 0.5).abs() < 0.005);
}

#[test]
fn oren_nayar_with_sigma_zero_is_lambert() {
    let f = Frame::tilted();
    let on = material(Brdf::OrenNayar, 0.0);
    let lambert = material(Brdf::Lambert, 0.0);
    for &(ti, pi, to, po) in PAIRS {
        let (l, v) = (f.dir(ti, pi), f.dir(to, po));
        let a = f_r(&on, f.n, l, v);
        assert!(
            (a - on.kd / std::f32::consts::PI).abs().max_element() < 1e-6,
            "{a}"
        );
        let (ta, tb) = (
            reflectance_term(&on, f.n, l, v),
            reflectance_term(&lambert, f.n, l, v),
        );
        assert!((ta - tb).abs().max_element() < 1e-6, "{ta} vs {tb}");
    }
    // With sigma > 0 it is not Lambert: backscatter (l = v) brightens.
    let rough = material(Brdf::OrenNayar, 0.5);
    let l = f.dir(60.0, 0.0);
    assert!(f_r(&rough, f.n, l, l).x > 1.05 * f_r(&on, f.n, l, l).x);
}

#[test]
fn lambert_is_the_lectures_l2() {
    let f = Frame::tilted();
    let m = material(Brdf::Lambert, 0.5);
    for &(ti, pi, to, po) in PAIRS {
        let (l, v) = (f.dir(ti, pi), f.dir(to, po));
        assert_eq!(reflectance_term(&m, f.n, l, v), m.kd * f.n.dot(l));
    }
    // Light from behind adds nothing.
    let below = -f.dir(30.0, 0.0);
    assert_eq!(reflectance_term(&m, f.n, below, f.n), Vec3::ZERO);
    // A physically based model's diffuse part agrees: pi * (kd / pi) * N.L.
    let on = material(Brdf::OrenNayar, 0.0);
    let l = f.dir(50.0, 10.0);
    assert!(
        (reflectance_term(&on, f.n, l, f.n) - m.kd * f.n.dot(l))
            .abs()
            .max_element()
            < 1e-6
    );
}

#[test]
fn phong_is_cos_delta_to_the_s() {
    let frame = Frame::z();
    let l = frame.dir(30.0, 0.0);
    // R = 2 (N.L) N - L, mirrored about the normal.
    let r = frame.dir(30.0, 180.0);
    for s in [1.0f32, 2.0, 10.0, 1000.0] {
        let m = Material {
            brdf: Brdf::Phong,
            kd: Vec3::ZERO,
            ks: Vec3::ONE,
            shininess: s,
            ..Material::default()
        };
        for delta_deg in [0.0f32, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0] {
            // V at angle delta from R, turned out of the plane of incidence.
            let delta = delta_deg.to_radians();
            let v = (r * delta.cos() + Vec3::Y * delta.sin()).normalize();
            let got = reflectance_term(&m, frame.n, l, v).x as f64;
            let want = (delta as f64).cos().powf(s as f64);
            let tolerance = if s >= 1000.0 {
                1e-3 * want + 1e-6
            } else {
                1e-5 * want + 1e-7
            };
            assert!(
                (got - want).abs() <= tolerance,
                "s = {s}, delta = {delta_deg}: {got} vs cos^s = {want}"
            );
        }
        // Beyond 90 degrees from R there is no highlight.
        let v = (r * (-0.5) + Vec3::Y * 0.75f32.sqrt()).normalize();
        assert_eq!(reflectance_term(&m, frame.n, l, v), Vec3::ZERO);
    }
    // Known values: cos(10 deg)^10 = 0.85805, cos(2 deg)^1000 = 0.54370.
    let m = |s: f32| Material {
        brdf: Brdf::Phong,
        kd: Vec3::ZERO,
        ks: Vec3::ONE,
        shininess: s,
        ..Material::default()
    };
    let at = |s: f32, d: f32| {
        reflectance_term(
            &m(s),
            frame.n,
            l,
            (r * d.to_radians().cos() + Vec3::Y * d.to_radians().sin()).normalize(),
        )
        .x
    };
    assert!(
        (at(10.0, 10.0) - 0.85805).abs() < 1e-5,
        "{}",
        at(10.0, 10.0)
    );
    assert!(
        (at(1000.0, 2.0) - 0.54370).abs() < 1e-3,
        "{}",
        at(1000.0, 2.0)
    );
}

#[test]
fn grazing_angles_give_numbers_not_nan() {
    // Found by the D quadrature above, which evaluates D at N.H = cos(pi/2) ~ 6e-17.
    for n_dot_h in [1e-3f32, 1e-10, 1e-12, 1e-17, 1e-30, 0.0] {
        for alpha in [0.0025f32, 0.01, 0.25, 1.0] {
            assert!(
                beckmann_d(n_dot_h, alpha).is_finite(),
                "Beckmann D({n_dot_h}, {alpha})"
            );
            assert!(
                ggx_d(n_dot_h, alpha).is_finite(),
                "GGX D({n_dot_h}, {alpha})"
            );
        }
    }
    // Light and viewer both a hair above the horizon.
    let n = Vec3::Z;
    for e in [1e-8f32, 1e-15, 1e-20, 1e-24, 1e-30] {
        let (l, v) = (
            Vec3::new(1.0, 0.0, e).normalize(),
            Vec3::new(-0.6, 0.8, e).normalize(),
        );
        for brdf in [Brdf::CookTorrance, Brdf::TorranceSparrow, Brdf::OrenNayar] {
            for roughness in [0.05f32, 0.3, 1.0] {
                let m = material(brdf, roughness);
                let (f, t) = (f_r(&m, n, l, v), reflectance_term(&m, n, l, v));
                assert!(
                    f.is_finite() && t.is_finite(),
                    "{brdf:?} roughness {roughness}, N.L = N.V = {e}: f_r {f}, term {t}"
                );
                assert!(t.max_element() <= 1e-6, "{t}");
            }
        }
    }
}
