//! T2-T4: a view's transparent surfaces composited over its lit opaque scene, as
//! render/passes/transparency.rs and peel.rs record them for ash. Each draw, far to near,
//! computes its own lit value I' (transparent.frag) and the blend applies T2 or T3 with the
//! material's constant C; depth is tested LESS against the opaque scene and never written.
//! `sort = "triangles"` draws index the frame's sorted list instead of the mesh's. With
//! `exact`, `peel_layers` layers are first peeled per pixel, farthest first: (1) every
//! fragment nearer than the scene's depth writes its depth into the peel layer with a MAX
//! blend, (2) a full-screen pass writes the layer as the scene's depth, (3) the surfaces
//! drawn again with depth EQUAL are exactly the layer's fragments, lit and blended; what
//! lies nearer than the last layer follows in the sorted order.

use super::super::execute::{bind_frame, color, depth_attachment, lit_variant, scene_key, Bound};
use super::super::pipelines::{Key, Pass};
use super::super::stencil;
use crate::plan::{FrontFace, LightSet, OutputVariant, Push, TransparentDraw};

/// What a view's transparency step draws.
pub struct Transparent<'a> {
    /// Far to near.
    pub draws: &'a [TransparentDraw],
    pub lights: Option<LightSet>,
    pub view: u32,
    pub view_front: FrontFace,
    /// A reflected view's: drawn where the mirror bit is set.
    pub in_mirror: bool,
    pub samples: u32,
    /// What the frame outputs (the lit draws' constants hold it).
    pub output: OutputVariant,
}

/// Records the step into the view's HDR target `hdr`.
pub fn record(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    t: &Transparent,
    hdr: &wgpu::TextureView,
    peel_layers: u32,
    label: &str,
) {
    let f = b.frame;
    let depth = f.depth.create_view(&Default::default());
    for _ in 0..peel_layers {
        let peel = f
            .peel
            .as_ref()
            .expect("a peel layer")
            .create_view(&Default::default());
        // 1. The layer's depth.
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(label),
                color_attachments: &[color(&peel, Some([0.0; 4]))],
                depth_stencil_attachment: Some(depth_attachment(&depth, false, true)),
                ..Default::default()
            });
            draw(&mut pass, pipeline_of, b, t, &|_| Pass::PeelDepth, false);
        }
        // 2. The layer's depth as the scene's.
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(label),
                color_attachments: &[],
                depth_stencil_attachment: Some(depth_attachment(&depth, false, true)),
                ..Default::default()
            });
            bind_frame(&mut pass, b, false);
            pass.set_bind_group(2, &f.sets.peel_targets_set, &[]);
            pass.set_bind_group(3, &f.sets.draw_set, &[0, t.view * f.view_stride]);
            pass.set_stencil_reference(stencil::reference(Pass::PeelStore, t.in_mirror));
            pass.set_pipeline(&pipeline_of(Key {
                in_mirror: t.in_mirror,
                ..Key::fixed(Pass::PeelStore, t.samples)
            }));
            pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
            pass.draw(0..3, 0..1);
        }
        // 3. The layer's fragments, lit and blended.
        blend(encoder, pipeline_of, b, t, hdr, &depth, true, label);
    }
    // What lies nearer than the last layer (everything, unpeeled), in sorted order.
    blend(encoder, pipeline_of, b, t, hdr, &depth, false, label);
}

/// Every draw lit and blended over `hdr`, tested EQUAL to the peeled layer (`peeled`) or
/// LESS than the scene's depth.
#[allow(clippy::too_many_arguments)]
fn blend(
    encoder: &mut wgpu::CommandEncoder,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    t: &Transparent,
    hdr: &wgpu::TextureView,
    depth: &wgpu::TextureView,
    peeled: bool,
    label: &str,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[color(hdr, None)],
        depth_stencil_attachment: Some(depth_attachment(depth, false, true)),
        ..Default::default()
    });
    let pass_of = |d: &TransparentDraw| Pass::Transparent {
        equation: d.blend.equation,
        peeled,
    };
    draw(&mut pass, pipeline_of, b, t, &pass_of, true);
}

/// Records every draw of `t` in order with the pipeline of `pass_of`, each with its
/// triangles (the mesh's, or the frame's sorted list's) and, when `blended`, its blend
/// constant; culled as the opaque scene's steps cull it.
fn draw(
    pass: &mut wgpu::RenderPass,
    pipeline_of: &mut dyn FnMut(Key) -> wgpu::RenderPipeline,
    b: &Bound,
    t: &Transparent,
    pass_of: &dyn Fn(&TransparentDraw) -> Pass,
    blended: bool,
) {
    let f = b.frame;
    bind_frame(pass, b, false);
    pass.set_vertex_buffer(0, b.scene.vertices.slice(..));
    let mut bound_indices = None;
    // Set only when it changes (execute.rs `draw_objects` says why).
    let mut bound: Option<wgpu::RenderPipeline> = None;
    for d in t.draws {
        let sorted = d.sorted_first.is_some();
        if bound_indices != Some(sorted) {
            let indices = match sorted {
                true => &f.sorted_indices,
                false => &b.scene.indices,
            };
            pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            bound_indices = Some(sorted);
        }
        let p = pass_of(d);
        let draw = &d.draw;
        let key = Key {
            in_mirror: t.in_mirror,
            variant: matches!(p, Pass::Transparent { .. })
                .then(|| lit_variant(t.lights.as_ref(), draw, t.output)),
            ..scene_key(p, draw, t.view_front, t.samples)
        };
        pass.set_stencil_reference(stencil::reference(p, t.in_mirror));
        let pipeline = pipeline_of(key);
        if bound.as_ref() != Some(&pipeline) {
            pass.set_pipeline(&pipeline);
            bound = Some(pipeline);
        }
        let push = Push {
            first_light: t.lights.map_or(0, |s| s.first),
            light_count: t.lights.map_or(0, |s| s.count),
            sorted_triangles: d.sorted_first.map_or(0, |k| k + 1),
        };
        pass.set_immediates(0, bytemuck::bytes_of(&push));
        pass.set_bind_group(
            3,
            &f.sets.draw_set,
            &[draw.object * f.draw_stride, t.view * f.view_stride],
        );
        pass.set_bind_group(4, &b.scene.texture_sets[draw.texture as usize], &[]);
        if blended {
            let [r, g, bl, a] = d.blend.constant.map(f64::from);
            pass.set_blend_constant(wgpu::Color { r, g, b: bl, a });
        }
        let first = draw.first_index;
        pass.draw_indexed(
            first..first + draw.index_count,
            draw.base_vertex,
            draw.object..draw.object + 1,
        );
    }
}
