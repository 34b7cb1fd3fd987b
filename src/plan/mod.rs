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
pub mod environment;
mod gpu_layout;
mod lights;
mod mirror;
mod packet;
mod pass;
mod peel;
mod pipeline_key;
mod planar;
mod preset;
mod request;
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
    GpuDraw, GpuEnergyRow, GpuFrame, GpuLight, GpuMaterial, GpuMaterialRecord, GpuObject,
    GpuShadowLayer, GpuView, Push, VolumePush,
};
pub use lights::LightSet;
pub use mirror::MirrorDraws;
pub use packet::{needs_stencil, uses_map, AtlasDesc, FramePacket, Output, ShadowLayerJob};
pub use pass::{
    derive_accesses, Access, Attachment, DrawCall, DrawList, Geometry, Lights, Load, Pass,
    PassKeys, Readback, Use, Work,
};
pub use peel::{Bounds, PeelCounts};
pub use pipeline_key::{
    Attachments, PipelineKey, Program, Specialization, VertexAttribute, VertexFormat,
};
pub use planar::{PlanarLightDraws, PlanarReceiver};
pub use preset::{
    Blend, Compare, Culling, DepthBias, Fixed, FixedFunction, Preset, Stencil, StencilFace,
    StencilOp,
};
pub use request::Request;
pub use scene_data::{
    check_storage_limit, Placement, SceneData, VolumeGeometry, FLOATS_PER_VERTEX,
};
pub use steps::{FramePlan, Stencilled, Step, StepKind, StepName, Surfaces, TransparentPart};
pub use targets::{Format, Target, TargetSize};
pub use transparency::{SortedTriangles, TransparentBlend, TransparentDraw};
pub use variant::{OutputVariant, Variant};
pub use volumes::{light_screen_bounds, VolumeDraw, VolumeLightDraws};
