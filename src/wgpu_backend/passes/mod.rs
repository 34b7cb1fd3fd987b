//! The wgpu recording of the steps beyond the forward ones, one file per pass as
//! render/passes/ has for ash; `execute.rs` dispatches to them.

pub mod deferred;
pub mod mirror;
pub mod planar;
pub mod transparency;
pub mod volumes;

use super::execute::{bind_frame, Bound};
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
    pass.set_bind_group(3, &f.draw_set, &[0, view * f.view_stride]);
    pass.set_pipeline(&pipeline_of(Key::fixed(Pass::StencilClear, samples)));
    pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
    pass.draw(0..3, 0..1);
}
