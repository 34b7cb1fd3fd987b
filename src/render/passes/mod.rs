//! One pass per file. Each builds its pipelines once (`new`) and records its draws into
//! a frame's command buffer (`record`); the order of passes is in `render::frame`.

pub mod depth_ambient;
pub mod encode;
pub mod lighting;
pub mod shadow_map;
pub mod shadow_volume;

use super::gpu::Push;
use super::gpu_scene::{Draw, GpuScene};
use crate::vk::{Cmd, Pipeline};

/// Draws every object with `pipeline`, one indexed draw each; the object's index rides
/// in firstInstance (gl_InstanceIndex). `keep` filters the draws.
pub(crate) fn draw_objects(
    cmd: &Cmd,
    gpu: &GpuScene,
    pipeline: &Pipeline,
    push: Push,
    cull_back: bool,
    keep: impl Fn(&Draw) -> bool,
) {
    cmd.bind_pipeline(pipeline);
    cmd.bind_set(pipeline, 0, &gpu.set);
    cmd.push(pipeline, &push);
    cmd.bind_vertex_buffer(&gpu.vertices);
    cmd.bind_index_buffer(&gpu.indices, 0);
    for d in gpu.draws.iter().filter(|d| keep(d)) {
        cmd.set_faces(d.two_sided || !cull_back, d.mirrored);
        cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object);
    }
}
