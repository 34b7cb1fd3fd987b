//! The environment's term at a surface point, integrated (docs/interface.md section 7):
//!
//!   E(n, v) = (1 / pi) * integral over the hemisphere of n of L(w) term(w) dw,
//!
//! with `term` the reflection model's own (`lighting::reflectance_term`, the very function
//! the lights use), so that every model has its environment response by definition. This is
//! the truth the GPU's prefiltered approximation is held to.
//!
//! The integral is estimated by stratified multiple importance sampling with a fixed seed
//! (reproducible to the bit): `REFERENCE_ENVIRONMENT_STRATA`^2 directions drawn from the
//! cosine lobe around n and as many from the model's specular lobe (Phong's around the
//! mirrored view, Blinn-Phong's and the microfacet models' half-vector distributions), all
//! weighted by the balance heuristic, whose estimator is unbiased for any term. A sun disc is
//! integrated apart over its own solid angle, `REFERENCE_SUN_STRATA`^2 directions uniform in
//! its cone: no hemisphere strata would find a 0.27-degree disc.

use crate::config::{REFERENCE_ENVIRONMENT_STRATA, REFERENCE_SUN_STRATA};
use crate::environment::Environment;
use crate::lighting::brdf::{beckmann_d, ggx_d, microfacet_alpha};
use crate::lighting::reflectance_term;
use crate::scene::{Brdf, Material};
use glam::{DVec3, Vec3};
use std::f32::consts::PI;

/// E(n, v): what the environment adds at a surface point of unit shading normal `n` seen
/// along the unit direction `v` (toward the viewer). Unshadowed: no visibility term.
pub fn environment_term(env: &Environment, m: &Material, n: Vec3, v: Vec3) -> Vec3 {
    integrate(
        env,
        m,
        n,
        v,
        REFERENCE_ENVIRONMENT_STRATA,
        REFERENCE_SUN_STRATA,
    )
}

/// [`environment_term`] with `k`^2 directions per technique and `sun`^2 on the sun's disc.
pub fn integrate(env: &Environment, m: &Material, n: Vec3, v: Vec3, k: u32, sun_k: u32) -> Vec3 {
    let lobe = Lobe::of(m, n, v);
    let n_lobe = if lobe.is_some() { k * k } else { 0 };
    let mut rng = Rng::seeded(n, v);
    // In f64: 2 x 48^2 terms summed in f32 drift by 1e-5 of the whole.
    let mut sum = DVec3::ZERO;
    let mut add = |w: Vec3| {
        if w.dot(n) <= 0.0 {
            return;
        }
        let pdf_sum = (k * k) as f32 * cosine_pdf(n, w)
            + lobe.as_ref().map_or(0.0, |l| n_lobe as f32 * l.pdf(w));
        if pdf_sum > 0.0 {
            sum += (env.radiance(w) * reflectance_term(m, n, w, v) / (PI * pdf_sum)).as_dvec3();
        }
    };
    for (u1, u2) in strata(k, &mut rng) {
        add(cosine_sample(n, u1, u2));
    }
    if let Some(lobe) = &lobe {
        for (u1, u2) in strata(k, &mut rng) {
            if let Some(w) = lobe.sample(u1, u2) {
                add(w);
            }
        }
    }
    if let Some(sun) = env.sun() {
        let s = sun_k;
        let cos_max = sun.angular_radius_deg.to_radians().cos();
        let d_omega = sun.solid_angle() / (s * s) as f32;
        let (t, b) = sun.direction.any_orthonormal_pair();
        for (u1, u2) in strata(s, &mut rng) {
            // Uniform in the cone: cos theta uniform in [cos_max, 1].
            let ct = 1.0 - u1 * (1.0 - cos_max);
            let w = around(sun.direction, t, b, ct, 2.0 * PI * u2);
            if w.dot(n) > 0.0 {
                sum += (sun.radiance * reflectance_term(m, n, w, v) * (d_omega / PI)).as_dvec3();
            }
        }
    }
    sum.as_vec3()
}

/// A reflection model's specular lobe, as a distribution of light directions.
enum Lobe {
    /// (w . axis)^s around the mirrored view (Phong, L8).
    Power { axis: Vec3, s: f32 },
    /// Half vectors from a density about n, reflected about them (Blinn-Phong's
    /// (n . h)^s, L10; the microfacet models' D(h) (n . h), L11).
    HalfVector { n: Vec3, v: Vec3, d: HalfDensity },
}

#[derive(Clone, Copy)]
enum HalfDensity {
    Power(f32),
    Ggx(f32),
    Beckmann(f32),
}

impl Lobe {
    fn of(m: &Material, n: Vec3, v: Vec3) -> Option<Lobe> {
        let specular = m.ks.max_element() > 0.0;
        match m.brdf {
            Brdf::Phong if specular => Some(Lobe::Power {
                axis: (2.0 * n.dot(v) * n - v).normalize_or(n),
                s: m.shininess,
            }),
            Brdf::BlinnPhong if specular => Some(Lobe::HalfVector {
                n,
                v,
                d: HalfDensity::Power(m.shininess),
            }),
            Brdf::CookTorrance => Some(Lobe::HalfVector {
                n,
                v,
                d: HalfDensity::Ggx(microfacet_alpha(m.roughness)),
            }),
            Brdf::TorranceSparrow => Some(Lobe::HalfVector {
                n,
                v,
                d: HalfDensity::Beckmann(microfacet_alpha(m.roughness)),
            }),
            _ => None,
        }
    }

    fn sample(&self, u1: f32, u2: f32) -> Option<Vec3> {
        match *self {
            Lobe::Power { axis, s } => {
                let ct = u1.powf(1.0 / (s + 1.0));
                let (t, b) = axis.any_orthonormal_pair();
                Some(around(axis, t, b, ct, 2.0 * PI * u2))
            }
            Lobe::HalfVector { n, v, d } => {
                let ct = d.sample_cos(u1);
                let (t, b) = n.any_orthonormal_pair();
                let h = around(n, t, b, ct, 2.0 * PI * u2);
                let v_dot_h = v.dot(h);
                (v_dot_h > 0.0).then(|| (2.0 * v_dot_h * h - v).normalize())
            }
        }
    }

    /// The density of [`Lobe::sample`] at the light direction `w`, per steradian.
    fn pdf(&self, w: Vec3) -> f32 {
        match *self {
            Lobe::Power { axis, s } => {
                let c = w.dot(axis);
                if c <= 0.0 {
                    0.0
                } else {
                    (s + 1.0) / (2.0 * PI) * c.powf(s)
                }
            }
            Lobe::HalfVector { n, v, d } => {
                let h = (w + v).normalize_or_zero();
                let (n_dot_h, v_dot_h) = (n.dot(h), v.dot(h));
                if n_dot_h <= 0.0 || v_dot_h <= 0.0 {
                    return 0.0;
                }
                d.pdf_h(n_dot_h) / (4.0 * v_dot_h)
            }
        }
    }
}

impl HalfDensity {
    /// cos theta_h of a half vector drawn by inverting the density's CDF at `u`.
    fn sample_cos(self, u: f32) -> f32 {
        match self {
            HalfDensity::Power(s) => u.powf(1.0 / (s + 1.0)),
            HalfDensity::Ggx(a) => ((1.0 - u) / (1.0 + (a * a - 1.0) * u)).max(0.0).sqrt(),
            HalfDensity::Beckmann(a) => {
                let tan2 = -a * a * (1.0 - u).max(f32::MIN_POSITIVE).ln();
                1.0 / (1.0 + tan2).sqrt()
            }
        }
    }

    /// The density of half vectors per steradian at n . h = `c`.
    fn pdf_h(self, c: f32) -> f32 {
        match self {
            HalfDensity::Power(s) => (s + 1.0) / (2.0 * PI) * c.powf(s),
            HalfDensity::Ggx(a) => ggx_d(c, a) * c,
            HalfDensity::Beckmann(a) => beckmann_d(c, a) * c,
        }
    }
}

fn cosine_pdf(n: Vec3, w: Vec3) -> f32 {
    n.dot(w).max(0.0) / PI
}

fn cosine_sample(n: Vec3, u1: f32, u2: f32) -> Vec3 {
    let (t, b) = n.any_orthonormal_pair();
    around(n, t, b, (1.0 - u1).sqrt(), 2.0 * PI * u2)
}

/// The unit direction at polar cosine `ct` and azimuth `phi` about `axis` (with `t`, `b`
/// completing its frame).
fn around(axis: Vec3, t: Vec3, b: Vec3, ct: f32, phi: f32) -> Vec3 {
    let st = (1.0 - ct * ct).max(0.0).sqrt();
    (t * (st * phi.cos()) + b * (st * phi.sin()) + axis * ct).normalize()
}

/// k x k jittered strata of the unit square.
fn strata(k: u32, rng: &mut Rng) -> impl Iterator<Item = (f32, f32)> + '_ {
    (0..k * k).map(move |i| {
        let (a, b) = ((i % k) as f32, (i / k) as f32);
        (
            ((a + rng.next()) / k as f32).min(1.0 - f32::EPSILON),
            ((b + rng.next()) / k as f32).min(1.0 - f32::EPSILON),
        )
    })
}

/// SplitMix64, seeded from the shading point's normal and view bits: the same point gives
/// the same estimate, neighbouring points independent jitter.
struct Rng(u64);

impl Rng {
    fn seeded(n: Vec3, v: Vec3) -> Rng {
        let mut seed = 0x5e4b_a0e7_0000_0001u64;
        for x in [n.x, n.y, n.z, v.x, v.y, v.z] {
            seed = seed.rotate_left(11) ^ u64::from(x.to_bits());
            seed = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
        Rng(seed)
    }

    /// Uniform in [0, 1).
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }
}
