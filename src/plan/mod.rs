//! The frame as data, in plain Rust with no backend type: what a scene uploads once
//! ([`SceneData`]), what one frame draws ([`FramePacket`]: draws with sort keys, lights in
//! GPU layout, shadow-map layers, volume lights, views) and in which order
//! ([`FramePlan`]: shadow-map layers, depth + ambient, stencil writers and lighting per
//! light, encode). A backend (`render/` for ash) executes the plan step by step; the
//! planner is unit-tested without a GPU (`tests.rs`). docs/architecture.md draws the frame.

mod gpu_layout;
mod mirror;
mod packet;
mod planar;
mod scene_data;
mod steps;
mod transparency;
mod variant;
mod volumes;

#[cfg(test)]
mod tests;

pub use crate::codes::DebugView;
pub use gpu_layout::{
    GpuDraw, GpuFrame, GpuLight, GpuMaterial, GpuObject, GpuShadowLayer, GpuView, Push, VolumePush,
};
pub use mirror::MirrorDraws;
pub use packet::{
    needs_stencil, uses_map, AtlasDesc, Draw, DrawClass, DrawGroup, FramePacket, FrontFace, Output,
    ShadowLayerJob, SortKey, View, CAMERA_VIEW,
};
pub use planar::{PlanarLightDraws, PlanarReceiver};
pub use scene_data::{Placement, SceneData, VolumeGeometry, FLOATS_PER_VERTEX};
pub use steps::{FramePlan, LightSet, Step, StepName, Surfaces};
pub use transparency::{SortedTriangles, TransparentBlend, TransparentDraw};
pub use variant::{OutputVariant, Variant};
pub use volumes::{light_screen_bounds, set_infinite_extrusion, VolumeDraw, VolumeLightDraws};

use crate::scene::{Scene, ShadowTechnique};
use crate::Result;

/// What a frame shows besides the scene itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderOptions {
    pub debug: Option<DebugView>,
    /// Scene index of the light the debug views show.
    pub debug_light: usize,
}

/// What the scene format describes but no backend draws yet: textures draw as untextured
/// surfaces, with a warning; so does a mirror material on an object that is no plane
/// (drawn as a plain surface) or that is transparent (drawn as transparent), and a planar
/// light with no receiver (D1 shadows only receivers: it lights everything, unshadowed).
/// `refraction = true` (T1) is the reference backend's alone: the ash backend warns and
/// draws the refraction-free model. Nothing is refused today; the `Result` stays for what
/// a later format key may need to refuse.
pub fn refuse_or_warn_unbuilt(scene: &Scene) -> Result<()> {
    let planar = scene
        .lights
        .iter()
        .any(|l| l.shadow == ShadowTechnique::Planar);
    if planar && !scene.objects.iter().any(|o| o.receives_planar_shadows) {
        log::warn!(
            "a planar light (D1) with no receiver (receives_planar_shadows = true on a plane) shadows nothing"
        );
    }
    if scene.render.refraction {
        log::warn!(
            "render.refraction = true: refraction (T1) is drawn by the reference backend only; \
             this backend draws the refraction-free model (T2/T3 straight through)"
        );
    }
    let used = || scene.objects.iter().map(|o| scene.material_of(o));
    for (unbuilt, what) in [
        (
            used().any(|m| m.mirror && m.is_transparent()),
            "a transparent mirror material is drawn transparent, reflecting nothing (L1 mirrors are opaque)",
        ),
        (
            scene
                .objects
                .iter()
                .any(|o| {
                    // A transparent one has the warning above (mirror_plane is None for it).
                    let m = scene.material_of(o);
                    m.mirror && !m.is_transparent() && scene.mirror_plane(o).is_none()
                }),
            "a mirror material on an object that is no plane is drawn as a plain surface (L1 mirrors are planar)",
        ),
    ] {
        if unbuilt {
            log::warn!("{what}: not built yet");
        }
    }
    Ok(())
}
