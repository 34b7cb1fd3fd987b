//! D1: one planar light's projective shadows into the stencil's count bits, and the
//! `darken` style's multiplication, as render/passes/planar_shadow.rs records them for ash.
//! Over the depth the depth step wrote (nothing else attached: the pipelines write no
//! colour), the counts zeroed first unless the step starts from the depth step's clear,
//! then per receiver: its visible pixels marked with the planar bit (depth EQUAL), every
//! other caster flattened onto its plane through the receiver's planar-shadow view setting
//! the count to 1 where the bit is set (the lecture's stencil clip, no depth test), and the
//! bit cleared again. The light's stencilled lighting step follows (count 0 is lit), or in
//! the `darken` style [`darken`] after every lighting step.

use super::super::execute::{bind_frame, color, draw_objects, scene_key, Bound};
use super::super::pipelines::{Key, Pass};
use super::super::stencil;
use super::over_depth_stencil;
use super::volumes::Target;
use crate::plan::{Draw, PlanarLightDraws, Push};

/// The step's inputs: the light's receivers and the draws they and the casters are.
pub struct Planar<'a> {
    pub light: &'a PlanarLightDraws,
    pub gpu_light: u32,
    /// What the view draws (the receivers it can mark).
    pub draws: &'a [Draw],
    /// Every caster of the world, also those a reflected view leaves out.
    pub casters: &'a [Draw],
    /// Which scene view this is: the receivers' flattened views for it.
    pub ordinal: usize,
    /// D1's `planar_clip` and `planar_lift`.
    pub clip: bool,
    pub lift: bool,
}

/// Leaves the count bits 1 on the receivers' pixels in the light's planar shadow, 0
/// elsewhere, and the planar bit clear everywhere.
pub fn record(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    planar: &Planar,
    t: &Target,
    label: &str,
) {
    let mut pass = over_depth_stencil(encoder, b.frame, &[], label);
    if t.clear_first {
        super::clear_counts(&mut pass, b, pipeline_of, t.view, t.samples);
    }
    let push = Push {
        first_light: planar.gpu_light,
        light_count: 1,
        ..Push::default()
    };
    let front = t.view_front;
    let samples = t.samples;
    let shadow = Pass::PlanarShadow {
        clip: planar.clip,
        lift: planar.lift,
    };
    for r in &planar.light.receivers {
        let Some(receiver) = planar.draws.iter().find(|d| d.object == r.object) else {
            continue;
        };
        receiver_with(&mut pass, pipeline_of, b, t, push, receiver, true);
        // Flattened, a triangle may face either way: cull none.
        pass.set_stencil_reference(stencil::reference(shadow, false));
        let casters = planar
            .casters
            .iter()
            .filter(|d| d.casts_shadows && d.object != r.object);
        let mut of = |d: &Draw| {
            pipeline_of(Key {
                triangles: false,
                cull: false,
                ..scene_key(shadow, d, front, samples)
            })
        };
        draw_objects(
            &mut pass,
            b,
            r.view(planar.ordinal),
            casters,
            &mut of,
            push,
            false,
        );
        receiver_with(&mut pass, pipeline_of, b, t, push, receiver, false);
    }
}

/// The receiver `r` with the culling the depth step drew it with, so exactly its visible
/// pixels pass depth EQUAL, setting the planar bit (`mark`) or clearing it; the front face
/// is pipeline state, hence the key per draw.
fn receiver_with(
    pass: &mut wgpu::RenderPass,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    t: &Target,
    push: Push,
    r: &Draw,
    mark: bool,
) {
    let p = Pass::PlanarMark { mark };
    pass.set_stencil_reference(stencil::reference(p, false));
    let mut of = |d: &Draw| {
        pipeline_of(Key {
            triangles: false,
            ..scene_key(p, d, t.view_front, t.samples)
        })
    };
    draw_objects(pass, b, t.view, std::iter::once(r), &mut of, push, false);
}

/// D1 darken: the HDR target times planar_darken (darken.frag, multiplied by the blend)
/// where the count bits are not 0, sample by sample.
pub fn darken(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    hdr: &wgpu::TextureView,
    samples: u32,
    label: &str,
) {
    let f = b.frame;
    let mut pass = over_depth_stencil(encoder, f, &[color(hdr, None)], label);
    bind_frame(&mut pass, b, false);
    pass.set_bind_group(
        3,
        &f.sets.draw_set,
        &[0, crate::plan::CAMERA_VIEW * f.view_stride],
    );
    pass.set_pipeline(&pipeline_of(Key::fixed(Pass::Darken, samples)));
    pass.set_stencil_reference(stencil::reference(Pass::Darken, false));
    pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
    pass.draw(0..3, 0..1);
}
