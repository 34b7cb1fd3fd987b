//! senka: a Vulkan-native reference renderer of the lecture "Lighting and shading".
//!
//! Layers, top to bottom: `render` (frame orchestration, one file per pass) on top of
//! `vk` (the only module that names `ash` types), `scene` + `geometry` (plain Rust) and
//! `reference` (the CPU ray caster every GPU pixel is checked against).

pub mod backend;
pub mod codes;
pub mod config;
pub mod driver_notes;
pub mod environment;
pub mod error;
pub mod exr;
pub mod files;
pub mod gallery;
pub mod geometry;
pub mod lighting;
pub mod measure;
pub mod output;
pub mod parallel;
pub mod plan;
pub mod reference;
pub mod render;
pub mod scene;
pub mod spec;
pub mod text;
pub mod vk;
pub mod wayland_log;
#[cfg(feature = "wgpu")]
pub mod wgpu_backend;
pub mod window;
pub use error::{Error, Result};
