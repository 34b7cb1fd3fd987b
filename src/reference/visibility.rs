//! The truth every shadow technique is held to: what a surface point sees of a light.
//!
//! - Self-shadowing of casters (docs/interface.md): a caster's polygon whose plane, on the
//!   side the viewer sees, faces away from a light with a technique other than `none` and
//!   `planar` lies in its own shadow from that light, before any ray is cast
//!   ([`self_shadowed`]; include/light_sum.glsl applies the same rule on the GPU).
//! - A point source (every technique, and `pcss` of a light of size 0): one shadow ray from
//!   the point, offset by the shadow-ray epsilon along the geometric normal on the light's
//!   side, to the light's position (to infinity for a directional light); blocked by any
//!   caster triangle, whichever side it shows. Visibility 0 or 1.
//! - A `pcss` light of size (D2's soft shadows): the unoccluded fraction of the light's disc
//!   seen from the point. A point or spot light is a disc of `radius` centred on its
//!   position and facing the point; a directional light a disc of radius
//!   tan(`angular_radius_deg`) one unit away along its direction, facing the point (rays
//!   leave toward it and run to infinity). The fraction is estimated by shadow rays to
//!   N x N equal-area strata of the disc (`REFERENCE_PCSS_STRATA`), each jittered by a
//!   fixed hash of the point and the stratum, so a render is the same every time.
//!   Shading still uses the light's centre (docs/interface.md).
//!
//! The GPU's PCSS only approximates that fraction, so the pixels where it lies strictly
//! between 0 and 1, and those within `REFERENCE_PCSS_MASK_MARGIN` radii of the disc's
//! shadow (rays to a ring that much wider disagree with the disc), are reported as
//! penumbra: the discontinuity mask leaves them out of pixel comparisons, and the pcss
//! tests bound the error there instead (tests/shadow_pcss.rs).

use super::bvh::{Ray, CASTS_SHADOWS};
use super::Reference;
use crate::config::{
    REFERENCE_FRAGILE_TOLERANCE, REFERENCE_PCSS_MASK_MARGIN, REFERENCE_PCSS_MASK_RAYS,
    REFERENCE_PCSS_STRATA,
};
use crate::scene::{Light, LightKind, ShadowTechnique};
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, TAU};

/// Where a light's shadow rays go from one surface point.
struct Rays {
    origin: Vec3,
    /// The light's centre: a point (rays end there) or, for a directional light, the unit
    /// direction toward it (rays run to infinity).
    centre: Vec3,
    directional: bool,
    /// Unit axes of the light's disc, perpendicular to the direction from the point.
    u: Vec3,
    v: Vec3,
}

impl Rays {
    /// Whether the ray toward the disc point at `offset` (world units in the disc's plane,
    /// or for a directional light in the plane one unit away) reaches the light.
    fn reaches(&self, r: &Reference, offset: Vec2) -> bool {
        let lateral = self.u * offset.x + self.v * offset.y;
        let (dir, t_max) = if self.directional {
            (self.centre + lateral, f32::INFINITY)
        } else {
            (self.centre + lateral - self.origin, 1.0)
        };
        // A masked caster blocks only where it covers the ray (level 0: no footprint).
        let ray = Ray::new(self.origin, dir);
        !r.world.bvh.any_covered(
            &ray,
            0.0,
            t_max,
            |t| t.flags & CASTS_SHADOWS != 0,
            |t, b| r.covers(&ray, t, b),
        )
    }
}

impl Reference<'_> {
    fn rays(&self, p: Vec3, ng: Vec3, light: &Light) -> Rays {
        let (toward, directional) = match light.kind {
            LightKind::Directional { direction } => (-direction, true),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                (position - p, false)
            }
        };
        // Leave the surface on the light's side so it cannot shadow itself (acne), by an
        // amount far below any feature so contact shadows stay.
        let origin = p + if ng.dot(toward) >= 0.0 { ng } else { -ng } * self.epsilon;
        let centre = light.position().unwrap_or_else(|| toward.normalize());
        let axis = if directional { toward } else { centre - origin };
        let (u, v) = axis.normalize_or(Vec3::Y).any_orthonormal_pair();
        Rays {
            origin,
            centre,
            directional,
            u,
            v,
        }
    }

    /// Hard visibility of `light` from the surface point `p` with geometric normal `ng`:
    /// the one ray to its centre.
    pub(super) fn unblocked(&self, p: Vec3, ng: Vec3, light: &Light) -> bool {
        self.rays(p, ng, light).reaches(self, Vec2::ZERO)
    }

    /// Visibility of `light` at `p` in [0, 1] (the disc's unoccluded fraction for a `pcss`
    /// light of size, else 0 or 1), and whether `p` lies in that light's penumbra or its
    /// margin (always false for a point source).
    pub(super) fn light_visibility(&self, p: Vec3, ng: Vec3, light: &Light) -> (f32, bool) {
        let size = light.size();
        if light.shadow != ShadowTechnique::Pcss || size <= 0.0 {
            return (self.unblocked(p, ng, light) as u32 as f32, false);
        }
        let rays = self.rays(p, ng, light);
        let n = REFERENCE_PCSS_STRATA;
        let seed = hash3(p);
        let mut reached = 0;
        for j in 0..n {
            for i in 0..n {
                let h = hash(seed ^ (j * n + i).wrapping_mul(0x9e37_79b9));
                let jitter = Vec2::new(unit(h), unit(hash(h)));
                let square = (Vec2::new(i as f32, j as f32) + jitter) / n as f32;
                reached += rays.reaches(self, concentric_disc(square) * size) as u32;
            }
        }
        let visibility = reached as f32 / (n * n) as f32;
        if reached != 0 && reached != n * n {
            return (visibility, true);
        }
        // Umbra or fully lit: a penumbra estimated a little wide still reaches here if a
        // wider disc's rim sees otherwise.
        let lit = reached != 0;
        let m = REFERENCE_PCSS_MASK_RAYS;
        let margin = (0..m).any(|k| {
            let angle = TAU * (k as f32 + 0.5) / m as f32;
            let rim = Vec2::from_angle(angle) * (size * REFERENCE_PCSS_MASK_MARGIN);
            rays.reaches(self, rim) != lit
        });
        (visibility, margin)
    }
}

/// The facing-away rule of docs/interface.md: whether the polygon with unit plane normal
/// `plane` (turned to the side the viewer sees) at `p` lies in its own shadow from `light`.
/// Only casters (`casts_shadows`) and lights whose technique counts occluders (not `none`,
/// not `planar`, which shadows receivers alone). The shadow ray alone cannot say so: it
/// leaves on the light's side of the polygon, and an open sheet has nothing there.
pub(super) fn self_shadowed(light: &Light, p: Vec3, plane: Vec3, casts_shadows: bool) -> bool {
    casts_shadows
        && !matches!(
            light.shadow,
            ShadowTechnique::None | ShadowTechnique::Planar
        )
        && plane.dot(toward(light, p)) <= 0.0
}

/// Whether [`self_shadowed`]'s decision at `p` lies within `REFERENCE_FRAGILE_TOLERANCE`
/// (in cosine) of the plane's edge-on position, where the GPU's plane normal (from the
/// position's screen derivatives) may decide the other way for the whole polygon.
pub(super) fn self_shadow_fragile(light: &Light, p: Vec3, plane: Vec3) -> bool {
    let cos = plane
        .normalize_or_zero()
        .dot(toward(light, p).normalize_or_zero());
    cos.abs() <= REFERENCE_FRAGILE_TOLERANCE
}

/// The direction from `p` toward `light` (unnormalised for point and spot lights), as the
/// GPU's `faces_light` takes it.
fn toward(light: &Light, p: Vec3) -> Vec3 {
    match light.kind {
        LightKind::Directional { direction } => -direction,
        LightKind::Point { position } | LightKind::Spot { position, .. } => position - p,
    }
}

/// Shirley and Chiu's concentric map of the unit square onto the unit disc: equal areas to
/// equal areas, so N x N strata of the square are N x N equal-area strata of the disc.
pub(super) fn concentric_disc(s: Vec2) -> Vec2 {
    let (a, b) = (2.0 * s.x - 1.0, 2.0 * s.y - 1.0);
    if a == 0.0 && b == 0.0 {
        return Vec2::ZERO;
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, FRAC_PI_2 - FRAC_PI_4 * (a / b))
    };
    Vec2::from_angle(phi) * r
}

/// A fixed 32-bit integer hash (the "lowbias32" finaliser of Chris Wellons' hash prospector):
/// every bit of the input moves about half the output bits.
fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

fn hash3(p: Vec3) -> u32 {
    hash(p.x.to_bits() ^ hash(p.y.to_bits() ^ hash(p.z.to_bits())))
}

/// The top 24 bits of `h` as a number in [0, 1).
fn unit(h: u32) -> f32 {
    (h >> 8) as f32 / (1u32 << 24) as f32
}
