//! Light from the whole sky (docs/interface.md section 7, "Environment light"): radiance
//! arriving from every direction, as a function of the direction alone (the environment is
//! infinitely far away and unshadowed). Plain Rust: the reference integrates it per pixel
//! (`reference/environment.rs`), the GPU backends read what `prefilter.rs` makes of it.
//!
//! A pixel's environment term is the integral over the hemisphere of the shading normal
//!
//!   E = (1 / pi) * integral of L(w) * term(w) dw,
//!
//! where term(w) is the reflection model's term for a light in direction w
//! (`lighting::reflectance_term`: pi f_r (N.L) for the physically based models, the lecture's
//! k_d (N.L) + k_s (...)^s for the others). So a solid angle dw of radiance L is a
//! directional light of intensity L dw / pi, and a Lambertian k_d under uniform radiance L
//! gives k_d L: `radiance` is in the units of `[ambient]`.

pub mod map;
pub mod prefilter;
pub mod sky;

use glam::Vec3;
pub use map::{EquirectMap, MapLight};
pub use sky::{Sky, Sun};
use std::f32::consts::PI;
use std::sync::Arc;

/// `[environment]`: what arrives from each direction.
#[derive(Clone, Debug, PartialEq)]
pub enum Environment {
    /// The same radiance from every direction: the white furnace when it is white.
    Uniform { radiance: Vec3 },
    /// `sky` from every direction above the plane normal to `up` (unit), `ground` from
    /// every direction below it.
    Hemisphere { sky: Vec3, ground: Vec3, up: Vec3 },
    /// The procedural sky of `sky.rs`: a gradient from horizon to zenith over a ground, and
    /// a sun disc.
    Sky(Sky),
    /// An equirectangular image (`map.rs`).
    Map(MapLight),
}

impl Environment {
    /// The radiance arriving along the unit direction `toward` (pointing away from the
    /// scene, toward where the light comes from), without the sun disc, which
    /// [`Environment::sun`] describes apart: an integral over directions meets a disc of
    /// 0.27 degrees only when it samples the disc itself.
    pub fn radiance(&self, toward: Vec3) -> Vec3 {
        match self {
            Environment::Uniform { radiance } => *radiance,
            Environment::Hemisphere { sky, ground, up } => {
                if toward.dot(*up) >= 0.0 {
                    *sky
                } else {
                    *ground
                }
            }
            Environment::Sky(s) => s.radiance(toward),
            Environment::Map(m) => m.radiance(toward),
        }
    }

    /// The sun disc, where the environment has one.
    pub fn sun(&self) -> Option<&Sun> {
        match self {
            Environment::Sky(s) => s.sun.as_ref(),
            _ => None,
        }
    }

    /// What a ray leaving the scene along `toward` sees: the radiance, and the sun's where
    /// the ray points into its disc (the background, mirrors and glass show this).
    pub fn seen(&self, toward: Vec3) -> Vec3 {
        let sun = self
            .sun()
            .filter(|s| s.contains(toward))
            .map_or(Vec3::ZERO, |s| s.radiance);
        self.radiance(toward) + sun
    }

    /// The equirectangular map, where the environment is one.
    pub fn map(&self) -> Option<&Arc<EquirectMap>> {
        match self {
            Environment::Map(m) => Some(&m.map),
            _ => None,
        }
    }
}

/// The irradiance E(n) / pi a Lambertian surface of normal `n` receives under a hemisphere
/// light, in closed form: the share of the cosine-weighted hemisphere around `n` that sees
/// the sky is (1 + cos theta) / 2, theta the angle between `n` and `up`, so
///
///   E / pi = sky (1 + cos theta) / 2 + ground (1 - cos theta) / 2.
///
/// A Lambertian k_d under it shows k_d times this.
pub fn hemisphere_irradiance(sky: Vec3, ground: Vec3, up: Vec3, n: Vec3) -> Vec3 {
    let c = n.dot(up).clamp(-1.0, 1.0);
    sky * (0.5 * (1.0 + c)) + ground * (0.5 * (1.0 - c))
}

/// The solid angle of a cone of half-angle `radius` (radians): 2 pi (1 - cos radius).
pub fn cone_solid_angle(radius: f32) -> f32 {
    // 1 - cos r = 2 sin^2(r / 2), without the cancellation of 1 - cos at 0.27 degrees.
    let s = (0.5 * radius).sin();
    4.0 * PI * s * s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hemisphere_irradiance_is_sky_facing_up_ground_facing_down_and_the_mean_sideways() {
        let (sky, ground) = (Vec3::new(1.0, 0.5, 0.25), Vec3::new(0.2, 0.1, 0.0));
        assert_eq!(hemisphere_irradiance(sky, ground, Vec3::Y, Vec3::Y), sky);
        assert_eq!(
            hemisphere_irradiance(sky, ground, Vec3::Y, -Vec3::Y),
            ground
        );
        let side = hemisphere_irradiance(sky, ground, Vec3::Y, Vec3::X);
        assert!((side - (sky + ground) * 0.5).abs().max_element() < 1e-7);
    }

    #[test]
    fn the_cone_solid_angle_is_2_pi_at_a_right_angle_and_pi_r2_when_small() {
        assert!((cone_solid_angle(PI / 2.0) - 2.0 * PI).abs() < 1e-5);
        let r = 0.27f32.to_radians();
        assert!((cone_solid_angle(r) / (PI * r * r) - 1.0).abs() < 1e-5);
    }
}
