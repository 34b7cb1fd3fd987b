//! D3's bounded extrusion: how far a volume's w = 0 vertices need to go, and which casters'
//! volumes a view can see at all.
//!
//! # The rule
//! The far vertices go to one plane `dot(n, x) = h` per light and frame instead of to
//! infinity: a vertex `p` of a caster goes to
//!
//! - point and spot lights: `x = L + t (p - L)`, `t = (h - n.L) / n.(p - L)`;
//! - directional lights (travel direction `d`): `x = p + t d`, `t = (h - n.p) / n.d`,
//!
//! where the plane is chosen by [`far_plane`] so that
//!
//! 1. every receiver lies strictly on the light's side: `n.x < h` on all corners of the
//!    receivers' bounds (`h` = their largest `n.x` plus a margin), and
//! 2. every ray from the light through a caster runs toward the plane: `n.(c - L) > 0`
//!    on all corners `c` of the casters' bounds (directional: `n.d > 0`).
//!
//! Both conditions are linear in the corner, so the corners decide them for the whole box.
//! By 2 the central projection of a caster triangle onto the plane is the triangle of its
//! projected corners, so the truncated prism of a triangle is exactly its infinite prism
//! cut by the half-space `n.x <= h`, and each wall quad (planar: it lies in the plane
//! through the light and its edge) is the infinite wall cut the same way. Every vertex is
//! extruded once, by itself, so neighbouring prisms' walls still cancel edge by edge (the
//! module documentation of `volume.rs`) and the drawn surface stays closed. The count the
//! stencil step leaves at a point `P` is the signed number of participating prisms holding
//! `P`; for every `P` with `n.P < h` (by 1, every receiver) the truncated and the infinite
//! prisms agree, so every count at a visible surface is the same. Nothing in that argument
//! depends on the view: it holds from the camera and from every mirror's reflected view
//! (`plan/mirror.rs`: they draw the same world-space volumes over real-world receivers).
//! Along the ray from the light through a caster point `x` (`y = L + s (x - L)`, `n.y`
//! growing with `s` by 2) the infinite prism holds `s >= 1`, the truncated one `1 <= s <= t`
//! (or, signed -1, `t <= s <= 1` for a caster beyond the plane, as one outside a ranged
//! light's reach can be), and a receiver has `s < t`: both count it exactly when `s >= 1`.
//! Depth-fail still sees the far caps: they are finite and the stencil pipelines clamp
//! depth, so a finite camera far plane cannot clip them; depth-pass (`auto`) needs the near
//! plane outside every volume, and the truncated volumes lie inside the infinite ones.
//! The near plane's cut of a depth-fail volume is unchanged (it only removes surfaces in
//! front of every visible point, which depth-fail does not count).
//!
//! # When the extrusion stays infinite
//! - A point light inside, or on the boundary of, the casters' bounds: no plane has every
//!   caster ahead of the light (condition 2), since volumes then leave in every direction.
//!   The camera's position plays no part: a camera inside the truncated region is handled
//!   like a camera inside an infinite volume (depth-fail counts behind the visible point).
//! - No receivers or no casters (nothing to bound), or bounds that are not finite.
//! - The shortest bounded extrusion is longer than `VOLUME_MAX_BOUNDED_EXTRUSION` times the
//!   receivers' diagonal (a ray that grazes the plane): such walls save no fill, and far
//!   vertices that far out lose the plane's position in f32.
//!
//! # Candidates
//! The plane's normal is one of the six axes or the light's own direction (toward the
//! casters' centre, or `d`); of those meeting both conditions the one whose longest
//! extrusion of a caster corner is shortest wins, since a wall's fill grows with its length.

use super::VolumeLight;
use crate::config::{VOLUME_FAR_PLANE_MARGIN, VOLUME_MAX_BOUNDED_EXTRUSION};
use crate::geometry::Aabb;
use glam::{Mat4, Vec3, Vec4};

/// How [`VolumeMesh::extract_as`] builds a volume's far end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Extrusion {
    /// The far vertices lie on a finite plane (`extrusion.rs`), not at infinity.
    pub bounded: bool,
    /// Far caps are drawn. Depth-pass counting can leave them out where no segment from
    /// the near plane to a receiver can reach them (`plan/volumes.rs`).
    ///
    /// Bounded far caps are a fan: one triangle `(apex∞, v∞, u∞)` per wall quad over its
    /// far edge `u∞ -> v∞`, not a reversed copy of every participating triangle (about 7x
    /// fewer triangles on the dragon). The far caps are a 2-chain in the far plane whose
    /// boundary is the walls' far edges reversed (the surface is closed); the fan has the
    /// same boundary, and two 2-chains in one plane with the same boundary are equal (their
    /// difference is a cycle in the plane, whose winding number is 0 far away and so 0
    /// everywhere). So every point of the plane is covered the same signed number of
    /// times. Every receiver is at least the margin off the plane, so all the fan's
    /// fragments at a pixel pass or fail the depth test together and their stencil
    /// increments sum (mod 64) to the far caps'. At infinity (w = 0) the plane is the sphere
    /// of directions, where chains with one boundary can differ by the whole sphere, so
    /// infinite volumes keep their triangle caps.
    pub far_caps: bool,
}

impl Extrusion {
    /// The classic volume: to infinity, with far caps (empty for a directional light).
    pub const INFINITE: Extrusion = Extrusion {
        bounded: false,
        far_caps: true,
    };
}

/// The far plane `(n, h)` of the bounded extrusion (module documentation), or `None` where
/// the volumes must go to infinity. `light`, `casters` and `receivers` are in world space;
/// `receivers` bounds every surface the light's counts are read at.
pub fn far_plane(light: VolumeLight, casters: Aabb, receivers: Aabb) -> Option<Vec4> {
    let finite = |b: &Aabb| b.min.is_finite() && b.max.is_finite();
    if casters.is_empty() || receivers.is_empty() || !finite(&casters) || !finite(&receivers) {
        return None;
    }
    let diagonal = receivers.diagonal();
    let margin = VOLUME_FAR_PLANE_MARGIN * diagonal;
    let towards = match light {
        VolumeLight::Point(l) if l.is_finite() => (casters.center() - l).normalize_or_zero(),
        VolumeLight::Directional(d) if d.is_finite() => d.normalize_or_zero(),
        _ => return None,
    };
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    let candidates = axes.iter().flat_map(|&a| [a, -a]).chain([towards]);
    let mut best: Option<(f32, Vec4)> = None;
    for n in candidates.filter(|n| *n != Vec3::ZERO) {
        let h = receivers
            .corners()
            .iter()
            .fold(f32::NEG_INFINITY, |m, c| m.max(n.dot(*c)))
            + margin;
        // The longest extrusion of a caster corner, or None where condition 2 fails.
        let longest = casters.corners().iter().try_fold(0.0f32, |m, &c| {
            let along = match light {
                VolumeLight::Point(l) => n.dot(c - l) / (c - l).length(),
                VolumeLight::Directional(d) => n.dot(d.normalize()),
            };
            (along > 0.0).then(|| m.max((h - n.dot(c)) / along))
        });
        if let Some(len) = longest.filter(|len| len.is_finite()) {
            if best.is_none_or(|(b, _)| len < b) {
                best = Some((len, n.extend(h)));
            }
        }
    }
    best.filter(|(len, _)| *len <= VOLUME_MAX_BOUNDED_EXTRUSION * diagonal)
        .map(|(_, plane)| plane)
}

/// Where `p` goes: its extrusion to `plane` (the vertex shader's equation), or `None`
/// for a plane the ray does not run toward.
pub fn extrude(light: VolumeLight, p: Vec3, plane: Vec4) -> Option<Vec3> {
    let n = plane.truncate();
    let (from, away) = match light {
        VolumeLight::Point(l) => (l, p - l),
        VolumeLight::Directional(d) => (p, d),
    };
    let along = n.dot(away);
    (along > 0.0).then(|| from + away * ((plane.w - n.dot(from)) / along))
}

/// Whether the volume of a caster inside `bounds` (world space) misses every view in
/// `view_projs` (world to clip space, depth in [0, 1], any far plane) entirely.
///
/// The volume lies in the region `bounds` sweeps away from the light, to `plane` or to
/// infinity, which is the set of non-negative combinations of the homogeneous points: the
/// 8 corners (w = 1) and their extrusions (on the plane with w = 1, or the directions
/// `(c - L, 0)`, `(d, 0)` at infinity). Each clip-space bound (x <= w, -w <= x, the same
/// for y, and 0 <= z) is linear in those coordinates, so when all 16 points break one of
/// them, every point of the volume does: it cannot reach a pixel.
pub fn volume_misses_views(
    view_projs: &[Mat4],
    light: VolumeLight,
    bounds: Aabb,
    plane: Option<Vec4>,
) -> bool {
    if bounds.is_empty() {
        return true;
    }
    let corners = bounds.corners();
    let mut points = [Vec4::ZERO; 16];
    for (k, &c) in corners.iter().enumerate() {
        points[k] = c.extend(1.0);
        points[8 + k] = match (plane, light) {
            (Some(plane), _) => match extrude(light, c, plane) {
                Some(x) => x.extend(1.0),
                None => return false,
            },
            (None, VolumeLight::Point(l)) => (c - l).extend(0.0),
            (None, VolumeLight::Directional(d)) => d.extend(0.0),
        };
    }
    view_projs.iter().all(|m| {
        let clip = points.map(|p| *m * p);
        let all = |f: &dyn Fn(Vec4) -> bool| clip.iter().all(|&c| f(c));
        all(&|c| c.x > c.w)
            || all(&|c| c.x < -c.w)
            || all(&|c| c.y > c.w)
            || all(&|c| c.y < -c.w)
            || all(&|c| c.z < 0.0)
    })
}

#[cfg(test)]
mod tests;
