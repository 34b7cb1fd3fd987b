//! One pass per file. Each takes what it draws (its pipelines, the packet's draws, the view
//! it is drawn from, the images it renders into) and records the barriers its images need
//! (`Cmd::use_image`); the order of the steps is the frame plan's (`render/execute.rs`).

pub mod depth_ambient;
pub mod encode;
pub mod forward_encoded;
pub mod lighting;
pub mod readback;
pub mod shadow_map;
pub mod shadow_volume;

use crate::plan::{Draw, FrontFace, Push};
use crate::vk::{Buffer, Cmd, Pipeline};

/// The scene's packed meshes, bound for indexed draws.
#[derive(Clone, Copy)]
pub struct Geometry<'a> {
    pub vertices: &'a Buffer,
    pub indices: &'a Buffer,
}

/// How draws are culled: back faces of one-sided materials, or (`CullNone`) neither face,
/// as casters are drawn into shadow maps (each caster triangle blocks light either way).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Culling {
    BackFaces,
    None,
}

/// Draws `draws` seen from `view`, one indexed draw each with the pipeline `pipeline_of`
/// gives it (bound only when it changes); the object's index rides in firstInstance
/// (gl_InstanceIndex, for the vertex shader) and in the push constants (for fragments).
pub fn draw_objects<'p>(
    cmd: &Cmd,
    geometry: Geometry,
    draws: impl Iterator<Item = &'p Draw>,
    pipeline_of: &dyn Fn(&Draw) -> &'p Pipeline,
    push: Push,
    view_front: FrontFace,
    culling: Culling,
) {
    cmd.bind_vertex_buffer(geometry.vertices);
    cmd.bind_index_buffer(geometry.indices);
    let mut bound: Option<*const Pipeline> = None;
    for d in draws {
        let pipeline = pipeline_of(d);
        if bound != Some(pipeline as *const Pipeline) {
            cmd.bind_pipeline(pipeline);
            bound = Some(pipeline);
        }
        cmd.push(
            pipeline,
            &Push {
                object: d.object,
                ..push
            },
        );
        let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
        cmd.set_faces(d.two_sided || culling == Culling::None, clockwise);
        cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object);
    }
}
