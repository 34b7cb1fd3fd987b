//! The wgpu recording of the steps beyond the forward ones, one file per pass as
//! render/passes/ has for ash; `execute.rs` dispatches to them.

pub mod deferred;
pub mod mirror;
pub mod planar;
pub mod transparency;
pub mod volumes;

use super::execute::{bind_frame, depth_attachment, Bound};
use super::frame::Frame;
use super::pipelines::{Key, Pass};
use crate::plan::Push;

/// Zeroes the stencil's count bits within the pass's scissor, keeping the planar and mirror
/// bits (ash: `clear_counts`, a masked full-screen draw: a cleared attachment loses them).
pub fn clear_counts(
    pass: &mut wgpu::RenderPass,
    b: &Bound,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    view: u32,
    samples: u32,
) {
    bind_frame(pass, b, false);
    let f = b.frame;
    pass.set_bind_group(3, &f.sets.draw_set, &[0, view * f.view_stride]);
    pass.set_pipeline(&pipeline_of(Key::fixed(Pass::StencilClear, samples)));
    pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
    pass.draw(0..3, 0..1);
}

/// A pass over the frame's depth-stencil target as the steps before it left it (depth and
/// stencil loaded and kept: the stencil steps and those drawn where its bits say), with
/// `colors` as its colour targets.
pub fn over_depth_stencil<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    f: &Frame,
    colors: &[Option<wgpu::RenderPassColorAttachment>],
    label: &str,
) -> wgpu::RenderPass<'e> {
    let depth = f.depth.create_view(&Default::default());
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: colors,
        depth_stencil_attachment: Some(depth_attachment(&depth, false, true)),
        ..Default::default()
    })
}
