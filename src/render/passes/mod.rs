//! One pass per file. Each takes what it draws (its pipelines, the packet's draws, the view
//! it is drawn from, the images it renders into) and records the barriers its images need
//! (`Cmd::use_image`); the order of the steps is the frame plan's (`render/execute.rs`).

pub mod depth_ambient;
pub mod encode;
pub mod forward_encoded;
pub mod lighting;
pub mod mirror;
pub mod peel;
pub mod planar_shadow;
pub mod present;
pub mod readback;
pub mod shadow_map;
pub mod shadow_volume;
pub mod transparency;

use crate::plan::{Draw, DrawGroup, FrontFace, Push};
use crate::render::frames::RecordStrides;
use crate::render::pipelines::Fixed;
use crate::vk::{
    Attachment, Buffer, Cmd, Contents, DescriptorSet, Image, ImageUse, Load, Pipeline,
    PipelineLayout, Rendering,
};

/// Begins a rendering over the HDR target and the scene's depth-stencil, both kept: the
/// stencil writers that test against what the depth step left.
fn begin_over_scene(cmd: &Cmd, hdr: &Image, depth: &Image) {
    cmd.use_image(hdr, ImageUse::ColorAttachment, Contents::Keep);
    cmd.use_image(depth, ImageUse::DepthStencilAttachment, Contents::Keep);
    cmd.begin_rendering(&Rendering {
        colors: &[Attachment::new(hdr, Load::Keep)],
        depth: Some(Attachment::new(depth, Load::Keep)),
        size: None,
    });
}

/// Zeroes the stencil's count bits, keeping the others: a masked full-screen draw, because
/// vkCmdClearAttachments would wipe the planar and mirror bits too.
fn clear_counts(cmd: &Cmd, pipelines: &Fixed) {
    cmd.bind_pipeline(&pipelines.stencil_clear);
    cmd.set_faces(true, false);
    cmd.draw(3);
}

/// The scene's packed meshes, bound for indexed draws.
#[derive(Clone, Copy)]
pub struct Geometry<'a> {
    pub vertices: &'a Buffer,
    pub indices: &'a Buffer,
}

/// Set 3 of a draw: the frame's record of the object drawn and of the view it is seen from,
/// at dynamic offsets (shaders-glsl/include/scene.glsl says why records).
#[derive(Clone, Copy)]
pub struct DrawRecords<'a> {
    pub layout: &'a PipelineLayout,
    pub set: &'a DescriptorSet,
    pub strides: RecordStrides,
    /// Set 4 by `Draw::texture` (`SceneBuffers::texture_sets`).
    pub textures: &'a [DescriptorSet],
}

impl DrawRecords<'_> {
    /// Binds set 4: texture `texture` of `Draw::texture` (0: none).
    pub fn bind_texture(&self, cmd: &Cmd, texture: u32) {
        cmd.bind_set_dynamic(self.layout, 4, &self.textures[texture as usize], &[]);
    }

    /// Binds object `object`'s record (any, for full-screen draws, which read none) and view
    /// `view`'s.
    pub fn bind(&self, cmd: &Cmd, object: u32, view: u32) {
        cmd.bind_set_dynamic(
            self.layout,
            3,
            self.set,
            &[object * self.strides.draw, view * self.strides.view],
        );
    }
}

/// How draws are culled: back faces of one-sided materials, or (`None`) neither face, as
/// casters are drawn into shadow maps and flattened onto planar receivers (each caster
/// triangle blocks light either way).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Culling {
    BackFaces,
    None,
}

/// Draws `draws` seen from view `view`, one indexed draw each with its object's record and
/// the pipeline `pipeline_of` gives its group (a shader variant: the packet sorts draws by
/// group, so the lookup, a hash of the variant, runs once per run of equal groups). Only
/// the object's record is bound per draw; pipeline, texture and faces when they change.
#[allow(clippy::too_many_arguments)]
pub fn draw_objects<'p>(
    cmd: &Cmd,
    records: &DrawRecords,
    view: u32,
    geometry: Geometry,
    draws: impl Iterator<Item = &'p Draw>,
    pipeline_of: &dyn Fn(&DrawGroup) -> &'p Pipeline,
    push: Push,
    view_front: FrontFace,
    culling: Culling,
) {
    cmd.bind_vertex_buffer(geometry.vertices);
    cmd.bind_index_buffer(geometry.indices);
    let mut bound: Option<(DrawGroup, &Pipeline)> = None;
    let mut texture = None;
    for d in draws {
        if texture != Some(d.texture) {
            records.bind_texture(cmd, d.texture);
            texture = Some(d.texture);
        }
        if bound.is_none_or(|(group, _)| group != d.group) {
            let pipeline = pipeline_of(&d.group);
            if bound.is_none_or(|(_, p)| !std::ptr::eq(p, pipeline)) {
                cmd.bind_pipeline(pipeline);
                cmd.push(pipeline, &push);
            }
            bound = Some((d.group, pipeline));
        }
        records.bind(cmd, d.object, view);
        let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
        cmd.set_faces(d.group.two_sided || culling == Culling::None, clockwise);
        // SAFETY: `d` comes from the packet of the scene whose buffers are bound: its range
        // and base vertex are where `SceneData::new` packed the object's mesh, whose
        // indices name its own vertices (`plan/scene_data.rs`), and `d.object` indexes the
        // packet's objects, which the frame's storage buffer holds.
        unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
    }
}
