//! What every part of the planner shares: the views a frame is drawn from and the draws
//! it issues, with the order they are issued in (`SortKey`). Its own file so that the
//! packet and the parts that fill it (mirrors, planar shadows, transparency) import it
//! and not each other.

use super::gpu_layout::GpuView;
use crate::codes::{Brdf, Shading};
use glam::{Mat4, Vec3, Vec4};

/// Which winding faces a view (a mirror's reflected view flips it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrontFace {
    CounterClockwise,
    Clockwise,
}

/// A view the scene is drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World to clip space, y up, depth in [0, 1] (the backend's correction applied later).
    pub view_proj: Mat4,
    pub eye: Vec3,
    pub front_face: FrontFace,
    /// Points with dot(plane, (p, 1)) < 0 are not drawn; (0, 0, 0, 1) keeps everything.
    pub clip_plane: Vec4,
    /// A second such plane, read by planar.vert alone (D1: the far side of a point light).
    pub clip_plane_2: Vec4,
    /// A mirror's reflected view (L1, `plan/mirror.rs`): drawn only where the stencil marks
    /// the mirror, into the reflection target.
    pub in_mirror: bool,
}

impl View {
    pub const NO_CLIP: Vec4 = Vec4::new(0.0, 0.0, 0.0, 1.0);

    pub fn gpu(&self, clip: Mat4) -> GpuView {
        let view_proj = clip * self.view_proj;
        // A planar-shadow view flattens onto a plane (D1's M): it has no inverse, and no
        // background is drawn through it.
        let m = view_proj.as_dmat4();
        let clip_to_world = match m.determinant() {
            det if det != 0.0 && det.is_finite() => m.inverse().as_mat4(),
            _ => Mat4::ZERO,
        };
        GpuView {
            view_proj,
            eye: self.eye.extend(1.0),
            clip_plane: self.clip_plane,
            clip_plane_2: self.clip_plane_2,
            clip_to_world,
        }
    }
}

/// The camera's view is always view 0; a shadow layer's view follows the camera's.
pub const CAMERA_VIEW: u32 = 0;

/// Whether a draw is composited over the opaque scene (T4) or part of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum DrawClass {
    Opaque = 0,
    Transparent = 1,
}

/// The draws one forward pipeline variant serves: its BRDF and shading model, and whether
/// its materials are two-sided (flat and Gouraud then evaluate both sides' terms before
/// the fragment stage, include/vertex_terms.glsl).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DrawGroup {
    pub brdf: Brdf,
    pub shading: Shading,
    pub two_sided: bool,
    /// Its materials have a kd texture: the texel is known per pixel only, so flat and
    /// Gouraud evaluate their corners per pixel too.
    pub textured: bool,
    /// Its materials have an alpha cut-off (glTF MASK): every pass that draws them takes
    /// a pipeline that discards what is cut off (`PipelineKey::masked`).
    pub masked: bool,
}

/// The order draws are issued in: opaque before transparent; opaque grouped by shader
/// variant (BRDF, shading model, two-sidedness) and then near to far (early depth rejects hidden
/// fragments before they are shaded); transparent far to near (T4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SortKey(pub u64);

impl SortKey {
    pub fn new(class: DrawClass, group: DrawGroup, view_depth: f32) -> SortKey {
        // Non-negative floats order like their bits; far to near inverts them.
        let depth = view_depth.max(0.0).to_bits() as u64;
        let key = match class {
            DrawClass::Opaque => {
                (group.brdf.gpu_code() as u64) << 40
                    | (group.shading.gpu_code() as u64) << 36
                    | (group.two_sided as u64) << 35
                    | (group.textured as u64) << 34
                    | (group.masked as u64) << 33
                    | depth
            }
            DrawClass::Transparent => u32::MAX as u64 - depth,
        };
        SortKey((class as u64) << 63 | key)
    }

    pub fn class(self) -> DrawClass {
        if self.0 >> 63 == 0 {
            DrawClass::Opaque
        } else {
            DrawClass::Transparent
        }
    }
}

/// One object's draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Draw {
    pub key: SortKey,
    pub object: u32,
    pub index_count: u32,
    pub first_index: u32,
    pub base_vertex: i32,
    /// det(model) < 0: the winding that faces the view flips.
    pub mirrored: bool,
    pub casts_shadows: bool,
    pub group: DrawGroup,
    /// The material's kd texture: 1 + its index in `SceneData::textures`, 0 for none.
    pub texture: u32,
}
