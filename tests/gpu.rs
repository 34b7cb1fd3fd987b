//! The tests that render in this process: one test binary, so that senka links once for
//! all of them and they share tests/common's one validating renderer (and its pipelines)
//! while the test harness runs them on every core. Each file is a module named after it:
//! `cargo test --release --features wgpu --test gpu lighting::` runs tests/lighting.rs.
//! Tests that take the wgpu backend's messages (logged process-wide, kept by the thread that
//! logged them) claim their own through `common::wgpu_log::own_messages`.

mod common;

mod bench_scenes;
mod debug_views;
mod environment_background;
mod environment_gpu;
mod exposure;
mod fidelity;
mod foundation;
mod frames_in_flight;
mod furnace_rendered;
mod gallery;
mod glass_shadows;
mod gltf;
mod golden;
mod hand_computed;
mod lecture_figures;
mod lighting;
mod linear_output;
mod mirrors;
mod negative_controls;
mod pipeline_cache;
mod planar_shadows;
mod ply;
mod reliability;
mod self_shadow;
mod shadow_cascades;
mod shadow_maps;
mod shadow_pcss;
mod shadow_volumes;
mod shipped_scenes;
mod soak;
mod textures;
mod transparency;
mod viewer;
mod volume_extrusion;
mod wgpu_draw_data;
mod wgpu_equivalence;
