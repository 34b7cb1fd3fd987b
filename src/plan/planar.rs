//! The CPU half of D1, per frame: for every planar light and every receiver (an object with
//! `receives_planar_shadows`, a plane), the receiver's world plane and the view the casters
//! are drawn from when they are flattened onto it: the camera's view times
//! `M = shadow_matrix(plane, light)` (`geometry::planar`), with the two clip planes that
//! keep only the caster points between the plane and the light (no anti-shadows).

use super::draw::{FrontFace, View};
use crate::geometry::planar::{directional_light, point_light, shadow_matrix};
use crate::scene::{LightKind, Scene, ShadowTechnique};
use glam::{Mat4, Vec4};

/// One receiver of one planar light: the object drawn to mark it, and the views
/// (`FramePacket::views`) the casters are flattened onto its plane with, one per scene view
/// (the camera's, then each mirror's: `FramePacket::scene_views`) from `first_view` on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanarReceiver {
    pub object: u32,
    pub first_view: u32,
}

impl PlanarReceiver {
    /// The flattened view seen through scene view number `ordinal`
    /// (`FramePacket::scene_view_ordinal`).
    pub fn view(&self, ordinal: usize) -> u32 {
        self.first_view + ordinal as u32
    }
}

/// Everything one planar light draws into the stencil.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarLightDraws {
    pub scene_light: usize,
    /// Receivers whose plane the light is not in (a light in the plane casts nothing on it).
    pub receivers: Vec<PlanarReceiver>,
}

/// Each planar light's receivers, their flattened views appended to `views`: one per view
/// in `seen_from` (the scene views: the camera's, then each mirror's), which it looks
/// through.
pub fn extract(scene: &Scene, seen_from: &[View], views: &mut Vec<View>) -> Vec<PlanarLightDraws> {
    let mut lights = vec![];
    for (li, light) in scene
        .lights
        .iter()
        .enumerate()
        .filter(|(_, l)| l.shadow == ShadowTechnique::Planar)
    {
        let l = match light.kind {
            LightKind::Directional { direction } => directional_light(direction),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                point_light(position)
            }
        };
        let mut receivers = vec![];
        for (oi, o) in scene.objects.iter().enumerate() {
            if !o.receives_planar_shadows {
                continue;
            }
            // Every vertex of a receiver lies in its plane (`scene::obj::is_plane`).
            let Some(mut plane) = o.world_plane() else {
                continue;
            };
            // Orient the plane so the light is on its positive side: then s(x) = p . (x, 1)
            // is the height of x above the plane toward the light, and h = p . l the
            // light's own (for a directional light, the cosine of its elevation).
            let mut h = plane.dot(l);
            if h < 0.0 {
                plane = -plane;
                h = -h;
            }
            if h <= crate::config::PLANAR_MIN_LIGHT_HEIGHT {
                continue;
            }
            let m: Mat4 = shadow_matrix(plane, l);
            // Keep 0 <= s(x) (nothing below the plane projects onto it) and, for a point or
            // spot light, s(x) <= h (nothing beyond the light: M's w = h - s(x) would turn
            // negative and the point project through the light onto the plane).
            let far = if l.w == 0.0 {
                View::NO_CLIP
            } else {
                Vec4::new(-plane.x, -plane.y, -plane.z, h - plane.w)
            };
            receivers.push(PlanarReceiver {
                object: oi as u32,
                first_view: views.len() as u32,
            });
            views.extend(seen_from.iter().map(|v| View {
                view_proj: v.view_proj * m,
                eye: v.eye,
                front_face: FrontFace::CounterClockwise,
                clip_plane: plane,
                clip_plane_2: far,
                in_mirror: v.in_mirror,
            }));
        }
        lights.push(PlanarLightDraws {
            scene_light: li,
            receivers,
        });
    }
    lights
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::primitives;
    use crate::scene::Object;
    use glam::{Vec2, Vec3};
    use std::sync::Arc;

    #[test]
    fn a_lifted_floor_has_its_world_plane() {
        let o = Object::new(
            "floor",
            Arc::new(primitives::plane(Vec2::splat(4.0))),
            Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)),
            0,
        );
        let p = o.world_plane().unwrap();
        assert!((p - Vec4::new(0.0, 1.0, 0.0, -0.5)).length() < 1e-6, "{p}");
    }
}
