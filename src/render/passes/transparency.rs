//! T2-T4: transparent surfaces composited over a view's lit opaque scene, far to near
//! (`plan/transparency.rs` orders them). Each draw computes its own lit intensity I'
//! (transparent.frag) and the blend unit applies T2 or T3 with the material's constant C
//! (`Blend::Interpolated`: I' (1 - k_t) + I'' k_t; `Blend::Filtered`: I' + I'' k_t O_t),
//! where I'' is what the HDR target already holds at that sample: the opaque scene, then
//! each transparent surface behind as it lands. Depth is tested LESS against the opaque
//! scene and never written, so every transparent surface in front of it is blended.
//!
//! `exact` (`peel.rs`) first peels the farthest layers per pixel, drawing each through
//! [`draw`], then draws what remains nearer in this same order.

use super::{begin_over_scene, DrawRecords, Geometry};
use crate::plan::{FrontFace, LightSet, Push, TransparentDraw};
use crate::vk::{Buffer, Cmd, Contents, Image, ImageUse, Pipeline};

/// What a view's transparency step draws.
pub struct Transparent<'a> {
    /// Far to near.
    pub draws: &'a [TransparentDraw],
    /// A draw's pipeline, for a peeled layer or not.
    pub pipeline_of: &'a dyn Fn(&TransparentDraw, bool) -> &'a Pipeline,
    pub geometry: Geometry<'a>,
    /// The frame's `sort = "triangles"` index list.
    pub sorted_indices: &'a Buffer,
    pub lights: Option<LightSet>,
    pub view: u32,
    pub view_front: FrontFace,
}

/// The images a transparency step blends into and tests against.
pub struct Target<'a> {
    pub hdr: &'a Image,
    pub depth: &'a Image,
    pub atlas: &'a Image,
}

/// The sorted step: every draw once, far to near.
pub fn record(cmd: &Cmd, records: &DrawRecords, t: &Transparent, target: &Target) {
    begin(cmd, target);
    draw(cmd, records, t, &|d| (t.pipeline_of)(d, false), true);
    cmd.end_rendering();
}

/// Begins a rendering that blends into the HDR target over the scene's depth.
pub fn begin(cmd: &Cmd, target: &Target) {
    cmd.use_image(target.atlas, ImageUse::FragmentRead, Contents::Keep);
    begin_over_scene(cmd, target.hdr, target.depth);
}

/// Records every draw of `t` in order with the pipeline `pipeline_of` gives it, each with
/// its triangles (the mesh's, or the frame's sorted list's) and, when `blended` (the
/// pipelines apply T2/T3), its blend constant.
pub fn draw<'p>(
    cmd: &Cmd,
    records: &DrawRecords,
    t: &Transparent<'p>,
    pipeline_of: &dyn Fn(&TransparentDraw) -> &'p Pipeline,
    blended: bool,
) {
    cmd.bind_vertex_buffer(t.geometry.vertices);
    let mut bound_indices: Option<bool> = None;
    let mut bound: Option<*const Pipeline> = None;
    for d in t.draws {
        let sorted = d.sorted_first.is_some();
        if bound_indices != Some(sorted) {
            cmd.bind_index_buffer(match sorted {
                true => t.sorted_indices,
                false => t.geometry.indices,
            });
            bound_indices = Some(sorted);
        }
        let pipeline = pipeline_of(d);
        if bound != Some(pipeline as *const Pipeline) {
            cmd.bind_pipeline(pipeline);
            bound = Some(pipeline);
        }
        cmd.push(
            pipeline,
            &Push {
                first_light: t.lights.map_or(0, |s| s.first),
                light_count: t.lights.map_or(0, |s| s.count),
                sorted_triangles: d.sorted_first.map_or(0, |k| k + 1),
            },
        );
        let draw = &d.draw;
        records.bind(cmd, draw.object, t.view);
        let clockwise = draw.mirrored != (t.view_front == FrontFace::Clockwise);
        cmd.set_faces(draw.group.two_sided, clockwise);
        if blended {
            cmd.set_blend_constants(d.blend.constant);
        }
        // SAFETY: the range is the object's in the scene's index buffer, or (sorted) the
        // frame's sorted list's, which holds the same triangles of the same mesh
        // (`plan/transparency.rs`), both bound above; the base vertex is where the mesh's
        // vertices were packed, and `draw.object` indexes the frame's objects.
        unsafe {
            cmd.draw_indexed(
                draw.index_count,
                draw.first_index,
                draw.base_vertex,
                draw.object,
            )
        };
    }
}
