//! `kind = "sky"`: a procedural sky for scenes that need no image file (docs/interface.md
//! section 7). Above the horizon the radiance runs linearly in the sine of the elevation
//! from `horizon` to `zenith`; below it is `ground`; the sun is a disc of constant radiance.
//!
//!   L(w) = horizon + (zenith - horizon) * (w . up)   where w . up >= 0
//!   L(w) = ground                                     where w . up < 0
//!
//! Linear in w . up, the sky's irradiance on a Lambertian surface has a closed form
//! ([`Sky::lambert_irradiance`]), which holds the reference's integral to something outside it.

use super::cone_solid_angle;
use glam::Vec3;
use std::f32::consts::PI;

/// The sun: a disc of constant radiance, `angular_radius_deg` around `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    /// Unit, from the scene toward the sun (a directional light's `direction` is the
    /// opposite: the way its light travels).
    pub direction: Vec3,
    pub angular_radius_deg: f32,
    pub radiance: Vec3,
}

impl Sun {
    /// The disc's solid angle, sr.
    pub fn solid_angle(&self) -> f32 {
        cone_solid_angle(self.angular_radius_deg.to_radians())
    }

    /// Whether the unit direction `toward` points into the disc.
    pub fn contains(&self, toward: Vec3) -> bool {
        toward.dot(self.direction) >= self.angular_radius_deg.to_radians().cos()
    }

    /// The intensity of the directional light that delivers the disc's irradiance at normal
    /// incidence: L * Omega / pi (a solid angle dw of radiance L is a directional light of
    /// intensity L dw / pi, docs/interface.md section 7).
    pub fn equivalent_intensity(&self) -> Vec3 {
        self.radiance * (self.solid_angle() / PI)
    }

    /// The radiance that makes the disc light like a directional light of intensity 1:
    /// `sun_radiance`'s default, pi / Omega.
    pub fn unit_radiance(angular_radius_deg: f32) -> f32 {
        PI / cone_solid_angle(angular_radius_deg.to_radians())
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sky {
    pub zenith: Vec3,
    pub horizon: Vec3,
    pub ground: Vec3,
    /// Unit: the zenith.
    pub up: Vec3,
    /// `None` where `sun_radiance` is 0.
    pub sun: Option<Sun>,
}

/// The documented defaults (docs/interface.md section 7): a clear blue sky over a grey-brown
/// ground with the sun 53 degrees up, whose irradiance equals a directional light of 1.
pub const DEFAULT_ZENITH: [f32; 3] = [0.15, 0.3, 0.6];
pub const DEFAULT_HORIZON: [f32; 3] = [0.6, 0.65, 0.7];
pub const DEFAULT_GROUND: [f32; 3] = [0.2, 0.18, 0.16];
pub const DEFAULT_SUN_DIRECTION: [f32; 3] = [0.3, 0.8, 0.5];
/// The Sun's angular radius seen from the Earth.
pub const DEFAULT_SUN_ANGULAR_RADIUS_DEG: f32 = 0.27;

impl Sky {
    /// The radiance toward `toward` (unit), the sun disc left out.
    pub fn radiance(&self, toward: Vec3) -> Vec3 {
        let e = toward.dot(self.up);
        if e >= 0.0 {
            self.horizon + (self.zenith - self.horizon) * e.min(1.0)
        } else {
            self.ground
        }
    }

    /// E(n) / pi of the sky without its sun on a Lambertian surface of unit normal `n`, in
    /// closed form: with c = n . up, the share of n's cosine-weighted hemisphere above the
    /// horizon is (1 + c) / 2 (as for the hemisphere light), and the gradient adds
    /// (zenith - horizon) times [`elevation_moment`]`(c)`.
    pub fn lambert_irradiance(&self, n: Vec3) -> Vec3 {
        let c = n.dot(self.up).clamp(-1.0, 1.0);
        let sky_share = 0.5 * (1.0 + c);
        self.horizon * sky_share
            + (self.zenith - self.horizon) * elevation_moment(c)
            + self.ground * (1.0 - sky_share)
    }
}

/// M(c) = (1 / pi) * the integral of (w . up)(w . n) over the directions w above both
/// planes (w . up >= 0 and w . n >= 0), with c = n . up = cos theta:
///
///   M(c) = 2 ((pi - theta) c + sin theta) / (3 pi),
///
/// 2/3 facing the zenith (the integral of cos^2 over a hemisphere is 2 pi / 3), 2 / (3 pi)
/// facing the horizon, 0 facing straight down. Checked against quadrature in the tests.
pub fn elevation_moment(c: f32) -> f32 {
    use std::f64::consts::PI;
    let c = f64::from(c.clamp(-1.0, 1.0));
    let theta = c.acos();
    let s = (1.0 - c * c).max(0.0).sqrt();
    (2.0 * ((PI - theta) * c + s) / (3.0 * PI)) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Midpoint quadrature of (1 / pi) * integral over the w . n >= 0 hemisphere of
    /// f(w) (w . n) dw, in (theta, phi) about n.
    fn quadrature(n: Vec3, f: impl Fn(Vec3) -> f32) -> f64 {
        let (t, b) = n.any_orthonormal_pair();
        let (k_theta, k_phi) = (400, 800);
        let mut sum = 0.0f64;
        for i in 0..k_theta {
            let theta = (i as f64 + 0.5) / k_theta as f64 * std::f64::consts::FRAC_PI_2;
            for j in 0..k_phi {
                let phi = (j as f64 + 0.5) / k_phi as f64 * 2.0 * std::f64::consts::PI;
                let (st, ct) = theta.sin_cos();
                let w = (t * (st * phi.cos()) as f32 + b * (st * phi.sin()) as f32 + n * ct as f32)
                    .normalize();
                sum += f64::from(f(w)) * ct * st;
            }
        }
        let d_omega = std::f64::consts::FRAC_PI_2 / k_theta as f64 * 2.0 * std::f64::consts::PI
            / k_phi as f64;
        sum * d_omega / std::f64::consts::PI
    }

    #[test]
    fn the_elevation_moment_is_the_integral_it_names() {
        assert!((elevation_moment(1.0) - 2.0 / 3.0).abs() < 1e-6);
        assert!(elevation_moment(-1.0).abs() < 1e-6);
        for deg in [0.0f32, 30.0, 60.0, 89.0, 90.0, 120.0, 170.0] {
            let n = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
            let q = quadrature(n, |w| w.y.max(0.0));
            let m = elevation_moment(n.y) as f64;
            assert!(
                (q - m).abs() < 2e-5,
                "{deg} deg: quadrature {q}, closed form {m}"
            );
        }
    }

    #[test]
    fn the_lambert_irradiance_is_the_sky_integrated() {
        let sky = Sky {
            zenith: Vec3::new(0.1, 0.3, 0.9),
            horizon: Vec3::new(0.7, 0.6, 0.5),
            ground: Vec3::new(0.2, 0.1, 0.05),
            up: Vec3::Y,
            sun: None,
        };
        for deg in [0.0f32, 45.0, 90.0, 135.0, 180.0] {
            let n = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
            let closed = sky.lambert_irradiance(n);
            for k in 0..3 {
                let q = quadrature(n, |w| sky.radiance(w)[k]);
                assert!(
                    (q - closed[k] as f64).abs() < 1e-4,
                    "{deg} deg, channel {k}: {q} vs {}",
                    closed[k]
                );
            }
        }
    }

    #[test]
    fn the_default_sun_lights_like_a_directional_light_of_one() {
        let r = DEFAULT_SUN_ANGULAR_RADIUS_DEG;
        let sun = Sun {
            direction: Vec3::Y,
            angular_radius_deg: r,
            radiance: Vec3::splat(Sun::unit_radiance(r)),
        };
        assert!((sun.equivalent_intensity() - Vec3::ONE).abs().max_element() < 1e-5);
        assert!(sun.contains(Vec3::Y));
        assert!(!sun.contains(Vec3::new(0.0, 1.0, 0.01).normalize()));
    }
}
