//! D3 pass 2: one light's shadow volumes into the stencil's count bits.
//!
//! Over the depth the depth step wrote: zero the count bits unless the step starts from the
//! depth step's clear (a masked full-screen draw, since vkCmdClearAttachments would wipe
//! the planar and mirror bits too), then draw every caster's volume with depth test LESS,
//! no depth or colour writes, cull none, and the two-sided stencil ops of
//! `PipelineDesc::stencil_volume_depth_fail` (or depth-pass where `auto` proved it exact).
//! The light's own lighting step follows with stencil EQUAL 0 (`lighting.rs`). The far
//! vertices go to the light's far plane where it has one (`geometry/volume/extrusion.rs`).

use super::{begin_over_scene, clear_counts, DrawRecords};
use crate::plan::{FrontFace, VolumeLightDraws, VolumePush};
use crate::render::pipelines::Fixed;
use crate::vk::{Buffer, Cmd, Image};

/// The stencil step's inputs: the volumes of one light and the static and per-frame
/// buffers they index.
pub struct Volumes<'a> {
    pub light: &'a VolumeLightDraws,
    /// The light's index among the frame's lights (the vertex shader extrudes from it).
    pub gpu_light: u32,
    pub vertices: &'a Buffer,
    pub indices: &'a Buffer,
}

/// Leaves in the count bits, per pixel (per sample with msaa), the signed number of volume
/// surfaces between the visible surface and the light.
#[allow(clippy::too_many_arguments)]
pub fn record(
    cmd: &Cmd,
    records: &DrawRecords,
    pipelines: &Fixed,
    volumes: &Volumes,
    view: u32,
    view_front: FrontFace,
    hdr: &Image,
    depth: &Image,
    clear_first: bool,
    scissor: Option<[u32; 4]>,
) {
    begin_over_scene(cmd, hdr, depth);
    if let Some(scissor) = scissor {
        cmd.set_scissor(scissor);
    }
    if clear_first {
        clear_counts(cmd, pipelines);
    }
    let pipeline = if volumes.light.depth_pass {
        &pipelines.volume_depth_pass
    } else {
        &pipelines.volume_depth_fail
    };
    cmd.bind_pipeline(pipeline);
    cmd.push(
        pipeline,
        &VolumePush::new(volumes.gpu_light, volumes.light.far_plane),
    );
    cmd.bind_vertex_buffer(volumes.vertices);
    cmd.bind_index_buffer(volumes.indices);
    for d in &volumes.light.draws {
        // Both faces count; a mirroring model (or view) flips which winding is front.
        let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
        cmd.set_faces(true, clockwise);
        records.bind(cmd, d.object, view);
        // SAFETY: `d` is a range of this frame's volume indices, extracted for the caster
        // `d.object` against the welded volume vertices bound here (`plan/volumes.rs`: each
        // index is below its caster's vertex count, `base_vertex` its first vertex).
        unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
    }
    cmd.end_rendering();
}
