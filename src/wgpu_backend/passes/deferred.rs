//! The deferred steps (render/passes/lighting.rs `Surfaces::Deferred` and encode.rs for
//! ash): one full-screen triangle at depth 1 tested GREATER against the scene's depth, so
//! exactly the covered pixels read their surface from the G-buffer (set 2's bindings 1 and
//! 2) and evaluate the step's lights, with no geometry drawn again. A lighting step adds
//! them into the HDR target (a stencilled one where the count bits are 0, within the
//! light's scissor); the fused encode step adds them to the HDR target's value and encodes
//! into the image cleared to the background's code.

use super::super::execute::{bind_frame, color, Bound};
use super::super::pipelines::{Key, Pass};
use super::super::stencil;
use super::over_depth_stencil;
use crate::plan::{LightSet, Push, Variant, CAMERA_VIEW};

/// One full-screen draw of `key`'s pipeline with set 2 `targets` and `lights` pushed.
fn full_screen(
    pass: &mut wgpu::RenderPass,
    b: &Bound,
    pipeline: &wgpu::RenderPipeline,
    targets: &wgpu::BindGroup,
    view: u32,
    lights: &LightSet,
) {
    bind_frame(pass, b, false);
    let f = b.frame;
    pass.set_bind_group(2, targets, &[]);
    pass.set_bind_group(3, &f.sets.draw_set, &[0, view * f.view_stride]);
    pass.set_pipeline(pipeline);
    let push = Push {
        first_light: lights.first,
        light_count: lights.count,
        ..Push::default()
    };
    pass.set_immediates(0, bytemuck::bytes_of(&push));
    pass.draw(0..3, 0..1);
}

/// Where a deferred lighting step adds its lights.
pub struct Target<'a> {
    /// The view's HDR target (a reflected view's: the reflection target).
    pub hdr: &'a wgpu::TextureView,
    pub view: u32,
    /// Drawn where the mirror bit is set.
    pub in_mirror: bool,
    /// Where the count bits are 0.
    pub stencilled: bool,
    pub scissor: Option<[u32; 4]>,
    /// The step's lights on every surface in view.
    pub variant: Variant,
}

/// A deferred lighting step: `lights` added into the view's HDR target.
pub fn lighting(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    lights: &LightSet,
    t: &Target,
    label: &str,
) {
    let f = b.frame;
    let mut pass = over_depth_stencil(encoder, f, &[color(t.hdr, None)], label);
    if let Some([x, y, w, h]) = t.scissor {
        pass.set_scissor_rect(x, y, w, h);
    }
    let p = Pass::DeferredLighting {
        stencilled: t.stencilled,
    };
    pass.set_stencil_reference(stencil::reference(p, t.in_mirror));
    let key = Key {
        in_mirror: t.in_mirror,
        variant: Some(t.variant),
        ..Key::fixed(p, 1)
    };
    let pipeline = pipeline_of(key);
    full_screen(
        &mut pass,
        b,
        &pipeline,
        &f.sets.gbuffer_targets_set,
        t.view,
        lights,
    );
}

/// The fused last step of a deferred frame: `lights` from the G-buffer plus the camera's
/// HDR target's value, encoded (`background_code` where no surface is).
pub fn encode(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    lights: &LightSet,
    variant: Variant,
    background_code: [u32; 4],
    label: &str,
) {
    let f = b.frame;
    let target = f.encoded.create_view(&Default::default());
    let mut pass = over_depth_stencil(
        encoder,
        f,
        &[color(&target, Some(background_code.map(f64::from)))],
        label,
    );
    let pipeline = pipeline_of(Key {
        variant: Some(variant),
        ..Key::fixed(Pass::DeferredEncode, 1)
    });
    full_screen(
        &mut pass,
        b,
        &pipeline,
        &f.sets.targets_set,
        CAMERA_VIEW,
        lights,
    );
}
