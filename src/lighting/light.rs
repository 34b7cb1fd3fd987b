//! Light sources: the direction L toward the light, attenuation (L6, L7), the spot
//! cone and the optional range.

use crate::scene::{Attenuation, Light, LightKind};
use glam::Vec3;

/// How light arrives at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incidence {
    /// Unit direction from the point toward the light.
    pub l: Vec3,
    /// f_att * spot factor, in [0, inf) (L6 is not clamped).
    pub factor: f32,
    /// Distance to the light; infinite for directional lights.
    pub distance: f32,
}

/// f_att of L6 / L7 at distance `d` (directional lights never call this).
pub fn attenuation(a: Attenuation, d: f32) -> f32 {
    match a {
        Attenuation::None => 1.0,
        // L6
        Attenuation::InverseSquare => 1.0 / (d * d),
        // L7: the clamp keeps f_att <= 1 near the light.
        Attenuation::Heuristic { c1, c2, c3 } => (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0),
    }
}

pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The spot factor for cos(angle between the axis and x - position): 1 inside the cone,
/// 0 beyond the cut-off, smoothstep between inner and cut-off.
pub fn spot_factor(cos_angle: f32, cutoff_deg: f32, inner_deg: f32) -> f32 {
    let cos_cutoff = cutoff_deg.to_radians().cos();
    if cos_angle < cos_cutoff {
        0.0
    } else if inner_deg < cutoff_deg {
        smoothstep(cos_cutoff, inner_deg.to_radians().cos(), cos_angle)
    } else {
        1.0
    }
}

/// L and the attenuation/spot factor of `light` at `p`; `None` where it adds nothing.
pub fn incidence(light: &Light, p: Vec3) -> Option<Incidence> {
    let (to_light, distance, spot) = match light.kind {
        LightKind::Directional { direction } => {
            return Some(Incidence {
                l: -direction,
                factor: 1.0,
                distance: f32::INFINITY,
            })
        }
        LightKind::Point { position } => (position - p, (position - p).length(), 1.0),
        LightKind::Spot {
            position,
            direction,
            cutoff_deg,
            inner_deg,
        } => {
            let d = (position - p).length();
            let cos_angle = direction.dot((p - position) / d);
            (
                position - p,
                d,
                spot_factor(cos_angle, cutoff_deg, inner_deg),
            )
        }
    };
    if light.range.is_some_and(|r| distance > r) || spot == 0.0 || distance == 0.0 {
        return None;
    }
    Some(Incidence {
        l: to_light / distance,
        factor: attenuation(light.attenuation, distance) * spot,
        distance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heuristic_attenuation_is_clamped_at_one() {
        let a = Attenuation::Heuristic {
            c1: 0.25,
            c2: 0.0,
            c3: 1.0,
        };
        assert_eq!(attenuation(a, 0.5), 1.0); // 1 / 0.5 = 2, clamped (L7)
        assert!((attenuation(a, 2.0) - 1.0 / 4.25).abs() < 1e-7);
        assert_eq!(attenuation(Attenuation::InverseSquare, 0.5), 4.0); // L6 is not clamped
    }

    #[test]
    fn spot_cone_is_hard_at_the_cutoff_and_smooth_inside_inner() {
        let c = |deg: f32| deg.to_radians().cos();
        assert_eq!(spot_factor(c(29.9), 30.0, 30.0), 1.0);
        assert_eq!(spot_factor(c(30.1), 30.0, 30.0), 0.0);
        assert_eq!(spot_factor(c(19.0), 30.0, 20.0), 1.0);
        let mid = spot_factor(c(25.0), 30.0, 20.0);
        assert!(mid > 0.0 && mid < 1.0);
    }

    #[test]
    fn range_cuts_the_light_off() {
        let mut l = Light::new(LightKind::Point {
            position: Vec3::ZERO,
        });
        l.range = Some(2.0);
        assert!(incidence(&l, Vec3::new(0.0, 1.9, 0.0)).is_some());
        assert!(incidence(&l, Vec3::new(0.0, 2.1, 0.0)).is_none());
    }
}
