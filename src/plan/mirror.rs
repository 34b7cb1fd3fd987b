//! The CPU half of L1's planar mirrors, per frame: for every mirror the camera can see the
//! reflecting side of, the reflected view the scene is drawn from where the stencil marks
//! the mirror, and the draws of that view (every object but the mirror itself).
//!
//! The reflected view is the camera's view times the reflection about the mirror's plane
//! (`geometry::planar::reflection_matrix`, L1 applied to points). Shading happens on the
//! real, unreflected world points with the eye reflected too, so every light, shadow map,
//! shadow volume and planar shadow is the real world's. The reflection's determinant is -1,
//! so the view's front faces wind clockwise. The mirror's plane, oriented toward the
//! camera, is the view's clip plane: what lies behind the mirror is not drawn (an oblique
//! near plane would do the same but break the infinite far plane that shadow volumes
//! need). One bounce: in a reflection, other mirrors are plain surfaces.

use super::draw::{Draw, FrontFace, View};
use super::transparency::TransparentDraw;
use crate::geometry::planar::{reflect_point, reflection_matrix};
use crate::scene::Scene;
use glam::Vec4;

/// One mirror of the frame.
#[derive(Clone, Debug, PartialEq)]
pub struct MirrorDraws {
    /// The mirror's own draw: marked in the stencil, left out of its own reflection.
    pub draw: Draw,
    /// Index into `FramePacket::views` of the reflected view.
    pub view: u32,
    /// The mirror's plane `(n, d)`, `n` toward the camera (the reflected view's clip plane).
    pub plane: Vec4,
    /// The reflected view's draws: the packet's, in their order, without the mirror.
    pub draws: Vec<Draw>,
    /// T4: the transparent draws, far to near from the reflected eye.
    pub transparent: Vec<TransparentDraw>,
}

/// The mirrors the camera may see reflect, among `draws` (the packet's, sorted), each with
/// its reflected view appended to `views`.
pub fn extract(
    scene: &Scene,
    camera: &View,
    draws: &[Draw],
    views: &mut Vec<View>,
) -> Vec<MirrorDraws> {
    let mut mirrors = vec![];
    for (object, plane) in scene.mirrors() {
        let side = plane.dot(camera.eye.extend(1.0));
        let two_sided = scene.material_of(&scene.objects[object]).two_sided;
        // The camera in the mirror's plane sees no reflection; behind a one-sided mirror it
        // sees nothing of it (the back face is culled).
        if side.abs() <= f32::EPSILON || (side < 0.0 && !two_sided) {
            continue;
        }
        let Some(&draw) = draws.iter().find(|d| d.object == object as u32) else {
            continue;
        };
        let plane = if side < 0.0 { -plane } else { plane };
        mirrors.push(MirrorDraws {
            draw,
            view: views.len() as u32,
            plane,
            draws: draws
                .iter()
                .filter(|d| d.object != draw.object)
                .copied()
                .collect(),
            transparent: vec![],
        });
        views.push(View {
            view_proj: camera.view_proj * reflection_matrix(plane),
            eye: reflect_point(plane, camera.eye),
            front_face: FrontFace::Clockwise,
            clip_plane: plane,
            clip_plane_2: View::NO_CLIP,
            in_mirror: true,
        });
    }
    mirrors
}
