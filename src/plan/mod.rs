//! The frame as data, in plain Rust with no backend type: what a scene uploads once
//! ([`SceneData`]), what one frame draws ([`FramePacket`]: draws with sort keys, lights in
//! GPU layout, shadow-map layers, volume lights, views) and in which order
//! ([`FramePlan`]: shadow-map layers, depth + ambient, stencil writers and lighting per
//! light, encode), and each step as passes ([`Pass`]: attachments, what it samples, draw
//! calls with their pipeline keys, `pass.rs`) over one table of fixed-function presets
//! (`preset.rs`). A backend (`render/` for ash, `wgpu_backend/`) translates the passes; the
//! planner is unit-tested without a GPU (`tests.rs`). docs/architecture.md draws the frame.

pub mod bindings;
mod draw;
mod gpu_layout;
mod mirror;
mod packet;
mod pass;
mod planar;
mod preset;
mod scene_data;
mod steps;
mod targets;
mod transparency;
mod variant;
mod volumes;

#[cfg(test)]
mod tests;

pub use crate::codes::DebugView;
pub use draw::{Draw, DrawClass, DrawGroup, FrontFace, SortKey, View, CAMERA_VIEW};
pub use gpu_layout::{
    GpuDraw, GpuFrame, GpuLight, GpuMaterial, GpuObject, GpuShadowLayer, GpuView, Push, VolumePush,
};
pub use mirror::MirrorDraws;
pub use packet::{needs_stencil, uses_map, AtlasDesc, FramePacket, Output, ShadowLayerJob};
pub use pass::{
    derive_accesses, Access, Attachment, Attachments, DrawCall, DrawList, Format, Geometry, Lights,
    Load, Pass, PassKeys, PipelineKey, Program, Readback, Specialization, Target, Use,
    VertexAttribute, VertexFormat, Work,
};
pub use planar::{PlanarLightDraws, PlanarReceiver};
pub use preset::{
    Blend, Compare, Culling, DepthBias, Fixed, FixedFunction, Preset, Stencil, StencilFace,
    StencilOp,
};
pub use scene_data::{Placement, SceneData, VolumeGeometry, FLOATS_PER_VERTEX};
pub use steps::{FramePlan, LightSet, Step, StepKind, StepName, Surfaces};
pub use targets::TargetSize;
pub use transparency::{SortedTriangles, TransparentBlend, TransparentDraw};
pub use variant::{OutputVariant, Variant};
pub use volumes::{light_screen_bounds, VolumeDraw, VolumeLightDraws};

/// What a frame is asked to show besides the scene itself (a backend's `RenderOptions`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Request {
    pub debug: Option<DebugView>,
    /// Scene index of the light the debug views show.
    pub debug_light: usize,
    /// D3 debug: every shadow volume goes to infinity (`volumes::extract`).
    pub infinite_extrusion: bool,
    /// The linear image is read back (`Step::ReadLinear`) instead of the encoded one: the
    /// HDR target holds the whole frame (no fused step), before tone mapping.
    pub linear: bool,
}
