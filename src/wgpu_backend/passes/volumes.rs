//! D3 pass 2: one light's shadow volumes into the stencil's count bits, as
//! render/passes/shadow_volume.rs records it for ash: over the depth the depth step wrote
//! (loaded, nothing else attached: the pipelines write no colour), the counts zeroed first
//! unless the step starts from the depth step's clear, then every caster's volume drawn
//! with depth LESS, no depth writes, cull none and the two-sided ops of `stencil.rs`
//! (depth-fail, or depth-pass where `auto` proved it exact), within the light's scissor.
//! The light's own lighting step follows with the counts tested against 0.

use super::super::execute::{bind_frame, Bound};
use super::super::pipelines::{Key, Pass};
use super::over_depth_stencil;
use crate::plan::{FrontFace, VolumeLightDraws, VolumePush};

/// The step's volumes: one light's casters, and which of the frame's lights it is (the
/// vertex shader extrudes away from it).
pub struct Volumes<'a> {
    pub light: &'a VolumeLightDraws,
    pub gpu_light: u32,
}

/// Where and how the step draws.
pub struct Target {
    pub view: u32,
    pub view_front: FrontFace,
    pub samples: u32,
    pub clear_first: bool,
    pub scissor: Option<[u32; 4]>,
}

/// Leaves in the count bits, per pixel (per sample at 4 samples), the signed number of
/// volume surfaces between the visible surface and the light.
pub fn record(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    volumes: &Volumes,
    t: &Target,
    label: &str,
) {
    let f = b.frame;
    let mut pass = over_depth_stencil(encoder, f, &[], label);
    if let Some([x, y, w, h]) = t.scissor {
        pass.set_scissor_rect(x, y, w, h);
    }
    if t.clear_first {
        super::clear_counts(&mut pass, b, pipeline_of, t.view, t.samples);
    }
    bind_frame(&mut pass, b, false);
    let vertices = b.volume_vertices.expect("the scene's volume vertices");
    pass.set_vertex_buffer(0, vertices.slice(..));
    pass.set_index_buffer(f.volume_indices.slice(..), wgpu::IndexFormat::Uint32);
    let push = VolumePush::new(volumes.gpu_light, volumes.light.far_plane);
    let depth_pass = volumes.light.depth_pass;
    // Set only when it changes (draw_objects says why).
    let mut bound: Option<wgpu::RenderPipeline> = None;
    for d in &volumes.light.draws {
        // Both faces count, so none is culled; a mirroring model (or view) flips which
        // winding is the front one, which is pipeline state here.
        let key = Key {
            clockwise: d.mirrored != (t.view_front == FrontFace::Clockwise),
            ..Key::fixed(Pass::Volume { depth_pass }, t.samples)
        };
        let pipeline = pipeline_of(key);
        if bound.as_ref() != Some(&pipeline) {
            pass.set_pipeline(&pipeline);
            pass.set_immediates(0, bytemuck::bytes_of(&push));
            bound = Some(pipeline);
        }
        pass.set_bind_group(
            3,
            &f.sets.draw_set,
            &[d.object * f.draw_stride, t.view * f.view_stride],
        );
        let first = d.first_index;
        pass.draw_indexed(
            first..first + d.index_count,
            d.base_vertex,
            d.object..d.object + 1,
        );
    }
}
