//! Fixed quadratures over the hemisphere for the BRDF tests (tests/brdf.rs,
//! tests/furnace.rs): no random sampling, accumulated in f64, each independent of the
//! quadrature build.rs integrates the energy tables with (src/lighting/energy_tables.rs).

#![allow(dead_code)]

use glam::{DVec3, Vec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// An orthonormal frame around a normal.
pub struct Frame {
    pub t: Vec3,
    pub b: Vec3,
    pub n: Vec3,
}

impl Frame {
    /// A normal that is not axis-aligned, so nothing relies on n = +z.
    pub fn tilted() -> Frame {
        let n = Vec3::new(0.3, 0.2, 0.93).normalize();
        let t = n.cross(Vec3::X).normalize();
        Frame {
            t,
            b: n.cross(t),
            n,
        }
    }

    pub fn z() -> Frame {
        Frame {
            t: Vec3::X,
            b: Vec3::Y,
            n: Vec3::Z,
        }
    }

    /// The unit direction at polar angle `theta` from n and azimuth `phi`, in degrees.
    pub fn dir(&self, theta_deg: f32, phi_deg: f32) -> Vec3 {
        let (st, ct) = theta_deg.to_radians().sin_cos();
        let (sp, cp) = phi_deg.to_radians().sin_cos();
        (self.t * (st * cp) + self.b * (st * sp) + self.n * ct).normalize()
    }
}

/// integral over [0, pi/2] of g(theta) d theta with tan(theta) = alpha tan(u): the
/// substitution spreads a lobe of width ~alpha over the whole u range, so a fixed
/// composite Simpson rule of `steps` (even) steps resolves alpha = 0.01 as well as 1.
pub fn integrate_theta(alpha: f64, steps: usize, g: impl Fn(f64) -> DVec3) -> DVec3 {
    let h = FRAC_PI_2 / steps as f64;
    (0..=steps)
        .map(|i| {
            let u = i as f64 * h;
            let (theta, dtheta_du) = if i == steps {
                (FRAC_PI_2, 1.0 / alpha)
            } else {
                let t = u.tan();
                (
                    (alpha * t).atan(),
                    alpha * (1.0 + t * t) / (1.0 + alpha * alpha * t * t),
                )
            };
            let w = if i == 0 || i == steps {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * g(theta) * dtheta_du
        })
        .sum::<DVec3>()
        * (h / 3.0)
}

/// Resolution of [`lobe_albedo`] and [`smooth_albedo`]: `Fine` doubles every step count of
/// `Coarse`, so the two differ by about the coarse one's integration error.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Steps {
    Coarse,
    Fine,
}

impl Steps {
    fn scale(self) -> usize {
        match self {
            Steps::Coarse => 1,
            Steps::Fine => 2,
        }
    }
}

/// integral of f(wi, wo) (N.wi) d omega_i of a lobe around the mirror direction of `wo`
/// (n = +z), for `f(wi)` given per colour channel: over the half vector h, where the lobe
/// is compact, wi = reflect(wo about h), d omega_i = 4 (wo.h) d omega_h; polar angle
/// tan-substituted at width `alpha`, azimuth by midpoints.
pub fn lobe_albedo(alpha: f64, wo: Vec3, steps: Steps, f: impl Fn(Vec3) -> Vec3) -> DVec3 {
    let wo = wo.as_dvec3();
    let phi_steps = 128 * steps.scale();
    let dphi = 2.0 * PI / phi_steps as f64;
    integrate_theta(alpha, 512 * steps.scale(), |theta_h| {
        let (st, ct) = theta_h.sin_cos();
        let ring: DVec3 = (0..phi_steps)
            .map(|j| {
                let phi = (j as f64 + 0.5) * dphi;
                let h = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                let o_h = wo.dot(h);
                if o_h <= 0.0 {
                    return DVec3::ZERO;
                }
                let wi = 2.0 * o_h * h - wo;
                if wi.z <= 0.0 {
                    return DVec3::ZERO;
                }
                f(wi.normalize().as_vec3()).as_dvec3() * (wi.z * 4.0 * o_h)
            })
            .sum();
        ring * (dphi * st)
    })
}

/// integral of f(wi) (N.wi) d omega_i (n = +z) of a smooth `f`, by midpoints in u =
/// (N.wi)^2 (which makes the cosine weight uniform: (N.wi) d omega = du d phi / 2) and phi.
pub fn smooth_albedo(steps: Steps, f: impl Fn(Vec3) -> Vec3) -> DVec3 {
    let (u_steps, phi_steps) = (512 * steps.scale(), 16 * steps.scale());
    let (du, dphi) = (1.0 / u_steps as f64, 2.0 * PI / phi_steps as f64);
    let mut sum = DVec3::ZERO;
    for i in 0..u_steps {
        let mu = ((i as f64 + 0.5) * du).sqrt();
        let s = (1.0 - mu * mu).sqrt();
        for j in 0..phi_steps {
            let phi = (j as f64 + 0.5) * dphi;
            let wi = DVec3::new(s * phi.cos(), s * phi.sin(), mu).as_vec3();
            sum += f(wi).as_dvec3();
        }
    }
    sum * (du * dphi / 2.0)
}
