//! L1: a planar mirror through the stencil's mirror bit, as render/passes/mirror.rs
//! records it for ash. [`mark`], once the camera's view is lit: the mirror drawn with depth
//! EQUAL sets the bit on its visible pixels and a full-screen triangle puts their depth
//! back at the far plane; the reflected view's own steps then draw into the reflection
//! target where the bit is set (`Key::in_mirror`); [`composite`] adds ks times the
//! reflection onto the mirror's own lit value there and clears the bit, after writing the
//! mirror's depth back when transparent surfaces follow (they are tested against it).

use super::super::execute::{bind_frame, color, depth_attachment, draw_objects, scene_key, Bound};
use super::super::pipelines::{Key, Pass};
use super::super::stencil;
use super::over_depth_stencil;
use crate::plan::{Draw, FrontFace, Push, CAMERA_VIEW};

/// The mirror drawn from the camera with `pass`'s pipeline (drawn `in_mirror` or not),
/// culled as its depth step drew it, so exactly its visible pixels pass an EQUAL test and an
/// ALWAYS write gives back its depth.
fn draw_mirror(
    pass: &mut wgpu::RenderPass,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    mirror: &Draw,
    (p, in_mirror): (Pass, bool),
    samples: u32,
) {
    pass.set_stencil_reference(stencil::reference(p, in_mirror));
    let mut of = |d: &Draw| {
        pipeline_of(Key {
            triangles: false,
            in_mirror,
            ..scene_key(p, d, FrontFace::CounterClockwise, samples)
        })
    };
    draw_objects(
        pass,
        b,
        CAMERA_VIEW,
        std::iter::once(mirror),
        &mut of,
        Push::default(),
        false,
    );
}

/// Marks `mirror`'s visible pixels and resets their depth.
pub fn mark(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    mirror: &Draw,
    samples: u32,
    label: &str,
) {
    let f = b.frame;
    let mut pass = over_depth_stencil(encoder, f, &[], label);
    draw_mirror(
        &mut pass,
        pipeline_of,
        b,
        mirror,
        (Pass::MirrorMark, false),
        samples,
    );
    let reset = Key {
        in_mirror: true,
        ..Key::fixed(Pass::MirrorResetDepth, samples)
    };
    pass.set_stencil_reference(stencil::reference(Pass::MirrorResetDepth, true));
    pass.set_bind_group(3, &f.sets.draw_set, &[0, CAMERA_VIEW * f.view_stride]);
    pass.set_pipeline(&pipeline_of(reset));
    pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
    pass.draw(0..3, 0..1);
}

/// Adds ks (the mirror's material, through its draw record) times the reflection target
/// onto the HDR target `hdr` where the mirror bit is set, clearing the bit; with
/// `restore_depth` the mirror's own depth is first written back there.
#[allow(clippy::too_many_arguments)]
pub fn composite(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    mirror: &Draw,
    restore_depth: bool,
    hdr: &wgpu::TextureView,
    samples: u32,
    label: &str,
) {
    let f = b.frame;
    let depth = f.depth.create_view(&Default::default());
    // A pass of its own, depth alone: its pipeline writes no colour.
    if restore_depth {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[],
            depth_stencil_attachment: Some(depth_attachment(&depth, false, true)),
            ..Default::default()
        });
        draw_mirror(
            &mut pass,
            pipeline_of,
            b,
            mirror,
            (Pass::MirrorRestoreDepth, true),
            samples,
        );
    }
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[color(hdr, None)],
        depth_stencil_attachment: Some(depth_attachment(&depth, false, true)),
        ..Default::default()
    });
    bind_frame(&mut pass, b, false);
    pass.set_bind_group(2, &f.sets.reflection_targets_set, &[]);
    pass.set_bind_group(
        3,
        &f.sets.draw_set,
        &[mirror.object * f.draw_stride, CAMERA_VIEW * f.view_stride],
    );
    pass.set_stencil_reference(stencil::reference(Pass::MirrorComposite, false));
    pass.set_pipeline(&pipeline_of(Key::fixed(Pass::MirrorComposite, samples)));
    pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
    pass.draw(0..3, 0..1);
}
