//! CPU checks of `senka::lighting::brdf` against the properties the lecture's models must
//! have: reciprocity, normalised normal distributions, energy conservation (white
//! furnace), Oren-Nayar's Lambert limit, and the lecture's own L2 / L8 formulas.
//! All integrals are fixed quadratures (no random sampling), accumulated in f64.

use glam::{DVec3, Vec3};
use senka::lighting::brdf::{beckmann_d, f_r, ggx_d, microfacet_alpha, reflectance_term};
use senka::scene::{Brdf, Material};
use std::f64::consts::{FRAC_PI_2, PI};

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

/// An orthonormal frame around a normal that is not axis-aligned, so nothing relies on
/// n = +z.
struct Frame {
    t: Vec3,
    b: Vec3,
    n: Vec3,
}

impl Frame {
    fn tilted() -> Frame {
        let n = Vec3::new(0.3, 0.2, 0.93).normalize();
        let t = n.cross(Vec3::X).normalize();
        Frame {
            t,
            b: n.cross(t),
            n,
        }
    }

    fn z() -> Frame {
        Frame {
            t: Vec3::X,
            b: Vec3::Y,
            n: Vec3::Z,
        }
    }

    /// The unit direction at polar angle `theta` from n and azimuth `phi`, in degrees.
    fn dir(&self, theta_deg: f32, phi_deg: f32) -> Vec3 {
        let (st, ct) = theta_deg.to_radians().sin_cos();
        let (sp, cp) = phi_deg.to_radians().sin_cos();
        (self.t * (st * cp) + self.b * (st * sp) + self.n * ct).normalize()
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
    assert_eq!(checked, 4 * 5 * PAIRS.len());
}

/// integral over [0, pi/2] of g(theta) d theta with tan(theta) = alpha tan(u): the
/// substitution spreads the lobe of width ~alpha over the whole u range, so a fixed
/// composite Simpson rule resolves alpha = 0.01 as well as alpha = 1.
fn integrate_theta(alpha: f64, g: impl Fn(f64) -> f64) -> f64 {
    const N: usize = 4096; // even
    let h = FRAC_PI_2 / N as f64;
    (0..=N)
        .map(|i| {
            let u = i as f64 * h;
            let t = if i == N { f64::INFINITY } else { u.tan() };
            let (theta, dtheta_du) = if t.is_infinite() {
                (FRAC_PI_2, 1.0 / alpha)
            } else {
                (
                    (alpha * t).atan(),
                    alpha * (1.0 + t * t) / (1.0 + alpha * alpha * t * t),
                )
            };
            let w = if i == 0 || i == N {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * g(theta) * dtheta_du
        })
        .sum::<f64>()
        * h
        / 3.0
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
                * integrate_theta(alpha as f64, |t| {
                    d(t.cos() as f32, alpha) as f64 * t.cos() * t.sin()
                });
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
        * integrate_theta(0.25, |t| {
            0.5 * ggx_d(t.cos() as f32, 0.25) as f64 * t.cos() * t.sin()
        });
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

/// Directional albedo of the specular lobe alone, integral of f_r(wi, wo) (N.wi) d omega_i,
/// with kd = 0 and f0 = 1 (a white furnace). Integrated over the half vector h, where
/// the lobe is compact: wi = reflect(wo about h), d omega_i = 4 (wo.h) d omega_h.
fn furnace_albedo(brdf: Brdf, roughness: f32, theta_o_deg: f32) -> f64 {
    let m = Material {
        brdf,
        roughness,
        kd: Vec3::ZERO,
        f0: Vec3::ONE,
        ..Material::default()
    };
    let frame = Frame::z();
    let wo = frame.dir(theta_o_deg, 0.0).as_dvec3();
    let alpha = microfacet_alpha(roughness) as f64;
    const PHI: usize = 512;
    let dphi = 2.0 * PI / PHI as f64;
    integrate_theta(alpha, |theta_h| {
        let (st, ct) = theta_h.sin_cos();
        let ring: f64 = (0..PHI)
            .map(|j| {
                let phi = (j as f64 + 0.5) * dphi;
                let h = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                let o_h = wo.dot(h);
                if o_h <= 0.0 {
                    return 0.0;
                }
                let wi = 2.0 * o_h * h - wo;
                if wi.z <= 0.0 {
                    return 0.0;
                }
                let f = f_r(&m, frame.n, wi.normalize().as_vec3(), wo.as_vec3());
                f.x as f64 * wi.z * 4.0 * o_h
            })
            .sum();
        ring * dphi * st
    })
}

#[test]
fn white_furnace_reflects_at_most_what_arrives() {
    let mut report = Vec::new();
    for brdf in [Brdf::CookTorrance, Brdf::TorranceSparrow] {
        for roughness in [0.1f32, 0.5, 1.0] {
            for theta_o in [0.0f32, 30.0, 60.0, 80.0] {
                let albedo = furnace_albedo(brdf, roughness, theta_o);
                report.push(format!(
                    "{brdf:?} r={roughness} theta_o={theta_o}: {albedo:.4}"
                ));
                assert!(
                    albedo <= 1.005,
                    "{brdf:?} roughness {roughness}, view {theta_o} deg: albedo {albedo}"
                );
                assert!(albedo > 0.0);
            }
        }
    }
    println!("{}", report.join("\n"));
    // A smooth mirror-like lobe seen head-on returns almost everything (F = 1, G ~ 1).
    for brdf in [Brdf::CookTorrance, Brdf::TorranceSparrow] {
        let a = furnace_albedo(brdf, 0.1, 0.0);
        assert!(a > 0.98, "{brdf:?}: {a}");
    }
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
