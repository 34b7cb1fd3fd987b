//! The ash backend's translation of a frame plan: each step's passes (`plan/pass.rs`)
//! become dynamic renderings of `vk` values, after the barriers their declared accesses
//! need, and each draw call the commands of its geometry; a timestamp named as the step
//! follows its passes. Nothing here decides what a frame draws, into which target or with
//! which state: the plan did.

use super::frames::RecordStrides;
use super::pipelines::Pipelines;
use super::resources::{SceneBuffers, Targets, VolumeBuffers};
use crate::plan::{
    Culling, Draw, DrawCall, DrawGroup, FramePacket, FramePlan, FrontFace, Geometry, Pass,
    PassKeys, Push, Readback, StepName, Target, TargetSize, Use, VolumePush, Work,
};
use crate::vk::{
    self, Buffer, Cmd, Contents, DescriptorSet, Image, ImageUse, Pipeline, PipelineLayout,
    Rendering, Timestamps,
};
use crate::{Error, Result};
use std::ops::Range;

/// What a recorded frame draws with.
pub struct FrameResources<'a> {
    pub layout: &'a PipelineLayout,
    pub frame_set: &'a DescriptorSet,
    pub draw_set: &'a DescriptorSet,
    pub strides: RecordStrides,
    pub pipelines: &'a Pipelines,
    pub scene: &'a SceneBuffers,
    pub volumes: Option<&'a VolumeBuffers>,
    pub volume_indices: &'a Buffer,
    pub sorted_indices: &'a Buffer,
    pub targets: &'a Targets,
    pub size: TargetSize,
    pub atlas: &'a Image,
    pub readback: Option<&'a Buffer>,
    pub stencil_readback: Option<&'a Buffer>,
    /// T4 `exact`: where a layer-count step's counts land.
    pub count_readback: Option<&'a Buffer>,
}

impl<'a> FrameResources<'a> {
    /// The image of `target`: the plan made sure the frame's targets have it.
    fn image(&self, target: Target) -> Result<&'a Image> {
        let t = self.targets;
        match target {
            Target::Hdr => Some(&t.hdr),
            Target::Reflection => t.reflection.as_ref(),
            Target::Encoded => Some(&t.encoded),
            Target::GBufferA => t.gbuffer.as_ref().map(|g| &g.a),
            Target::GBufferB => t.gbuffer.as_ref().map(|g| &g.b),
            Target::Depth => Some(&t.depth),
            Target::Peel => t.peel.as_ref(),
            Target::LayerCount => t.layer_counts.as_ref(),
            Target::GlassDepth => t.glass_depth.as_ref(),
            Target::GlassLit => Some(&t.glass_lit),
            Target::Atlas => Some(self.atlas),
            Target::Linear => t.linear.as_ref(),
        }
        .ok_or_else(|| Error::Unsupported(format!("the frame's targets have no {target:?}")))
    }

    /// Set 3 of a draw: the frame's record of the object drawn and of the view it is seen
    /// from, at dynamic offsets (shaders-glsl/include/scene.glsl says why records).
    fn bind_records(&self, cmd: &Cmd, object: u32, view: u32) {
        let offsets = [object * self.strides.draw, view * self.strides.view];
        cmd.bind_set_dynamic(self.layout, 3, self.draw_set, &offsets);
    }

    /// Set 4: texture `texture` of `Draw::texture` (0: none).
    fn bind_texture(&self, cmd: &Cmd, texture: u32) {
        let set = &self.scene.texture_sets[texture as usize];
        cmd.bind_set_dynamic(self.layout, 4, set, &[]);
    }
}

/// Records the works of `steps` (the plan's, step by step) into `cmd`, with a timestamp
/// after each, and before the first step of the frame (its timestamps start there).
pub fn record(
    cmd: &Cmd,
    plan: &FramePlan,
    (works, steps): (&[Vec<Work>], Range<usize>),
    packet: &FramePacket,
    r: &FrameResources,
    timestamps: &mut Timestamps,
) -> Result<()> {
    match steps.start {
        0 => {
            timestamps.reset(cmd);
            timestamps.mark(cmd, "start");
        }
        _ => timestamps.go_on_in(cmd),
    }
    cmd.bind_sets(r.layout, &[&r.scene.set, r.frame_set, &r.targets.set]);
    // Untextured: every pipeline's layout has set 4, and a set its shaders may use must be
    // bound even where they never sample it. Textured draws rebind it.
    r.bind_texture(cmd, 0);
    for (step, works) in plan.steps[steps.clone()].iter().zip(&works[steps]) {
        for work in works {
            match work {
                Work::Render(pass) => render(cmd, pass, packet, r)?,
                Work::Copy { from, to, accesses } => {
                    // A frame nobody reads back (a viewer's) skips the copy.
                    let buffer = match to {
                        Readback::Encoded | Readback::Linear => r.readback,
                        Readback::Stencil => r.stencil_readback,
                        Readback::LayerCounts => r.count_readback,
                    };
                    let Some(buffer) = buffer else { continue };
                    let image = r.image(*from)?;
                    for a in accesses {
                        cmd.use_image(r.image(a.target)?, use_of(a.target, a.next), Contents::Keep);
                    }
                    cmd.copy_image_to_buffer(image, *to == Readback::Stencil, buffer);
                    cmd.host_read_barrier();
                }
            }
        }
        timestamps.mark(cmd, StepName(step, packet).to_string());
    }
    Ok(())
}

/// The layout and stages a use of `target` takes (the atlas's depth has no stencil).
fn use_of(target: Target, next: Use) -> ImageUse {
    match (next, target) {
        (Use::ColorAttachment, _) => ImageUse::ColorAttachment,
        (Use::DepthAttachment, Target::Atlas) => ImageUse::DepthAttachment,
        (Use::DepthAttachment, _) => ImageUse::DepthStencilAttachment,
        (Use::Sampled, _) => ImageUse::FragmentRead,
        (Use::CopySource, _) => ImageUse::TransferSrc,
    }
}

fn attachment<'a>(
    r: &FrameResources<'a>,
    a: &crate::plan::Attachment,
) -> Result<vk::Attachment<'a>> {
    Ok(vk::Attachment {
        image: r.image(a.target)?,
        layer: a.layer,
        load: a.load,
        store: a.store,
    })
}

/// One pass: its barriers, then its draw calls in one rendering.
fn render(cmd: &Cmd, pass: &Pass, packet: &FramePacket, r: &FrameResources) -> Result<()> {
    for a in &pass.accesses {
        let contents = match a.discard {
            true => Contents::Discard,
            false => Contents::Keep,
        };
        cmd.use_image(r.image(a.target)?, use_of(a.target, a.next), contents);
    }
    let colors = pass
        .colors
        .iter()
        .map(|a| attachment(r, a))
        .collect::<Result<Vec<_>>>()?;
    let depth = pass.depth.as_ref().map(|a| attachment(r, a)).transpose()?;
    let keys = PassKeys::of(pass, packet, &r.size);
    cmd.begin_rendering(&Rendering {
        colors: &colors,
        depth,
        size: pass.area.map(|n| (n, n)),
    });
    if let Some(scissor) = pass.scissor {
        cmd.set_scissor(scissor);
    }
    let drawn = pass
        .draws
        .iter()
        .try_for_each(|call| draw(cmd, call, &keys, packet, r));
    cmd.end_rendering();
    drawn
}

fn draw(
    cmd: &Cmd,
    call: &DrawCall,
    keys: &PassKeys,
    packet: &FramePacket,
    r: &FrameResources,
) -> Result<()> {
    let view_front = packet.views[call.view as usize].front_face;
    let pipelines = r.pipelines;
    match call.geometry {
        Geometry::FullScreen { record } => {
            let pipeline = pipelines.get(&keys.key(call, None, None))?;
            r.bind_records(cmd, record, call.view);
            cmd.bind_pipeline(pipeline);
            cmd.push(pipeline, &call.push);
            cmd.set_faces(true, false);
            cmd.draw(3);
        }
        Geometry::Objects(list) => {
            // D2's casters read their object by instance (shadow_depth.vert): set 3 is
            // bound once for the layer's view, and no texture is read.
            let by_instance = call.program == crate::plan::Program::ShadowDepth;
            let culling = call.fixed.state().culling;
            cmd.bind_vertex_buffer(&r.scene.vertices);
            cmd.bind_index_buffer(&r.scene.indices);
            if by_instance {
                r.bind_records(cmd, 0, call.view);
            }
            draw_objects(
                cmd,
                r,
                call,
                list.iter(packet),
                &|g| pipelines.get(&keys.key(call, Some(g), None)),
                (view_front, culling),
                by_instance,
            )?;
        }
        Geometry::Volumes { volume_light } => {
            let light = &packet.volume_lights[volume_light];
            let pipeline = pipelines.get(&keys.key(call, None, None))?;
            let volumes = r.volumes.ok_or_else(|| {
                Error::Unsupported("a volume step without the scene's volume vertices".into())
            })?;
            cmd.bind_pipeline(pipeline);
            cmd.push(
                pipeline,
                &VolumePush::new(call.push.first_light, light.far_plane),
            );
            cmd.bind_vertex_buffer(&volumes.vertices);
            cmd.bind_index_buffer(r.volume_indices);
            for d in &light.draws {
                // Both faces count; a mirroring model (or view) flips which winding is front.
                let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
                cmd.set_faces(true, clockwise);
                r.bind_records(cmd, d.object, call.view);
                // SAFETY: `d` is a range of this frame's volume indices, extracted for the
                // caster `d.object` against the welded volume vertices bound here
                // (`plan/volumes.rs`: each index is below its caster's vertex count,
                // `base_vertex` its first vertex).
                unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
            }
        }
        Geometry::Transparent { .. } => transparent(cmd, call, keys, packet, r)?,
    }
    Ok(())
}

/// Draws `draws`, one indexed draw each with its object's record and the pipeline
/// `pipeline_of` gives its group (a shader variant: the packet sorts draws by group, so the
/// lookup, a hash of the key, runs once per run of equal groups). Only the object's record
/// is bound per draw; pipeline, texture and faces when they change.
fn draw_objects<'p>(
    cmd: &Cmd,
    r: &FrameResources,
    call: &DrawCall,
    draws: impl Iterator<Item = &'p Draw>,
    pipeline_of: &dyn Fn(&DrawGroup) -> Result<&'p Pipeline>,
    (view_front, culling): (FrontFace, Culling),
    by_instance: bool,
) -> Result<()> {
    let mut bound: Option<(DrawGroup, &Pipeline)> = None;
    let mut texture = None;
    for d in draws {
        // A masked caster reads its record and texture per draw (its cut-off's pipeline).
        let by_instance = by_instance && !d.group.masked;
        if !by_instance && texture != Some(d.texture) {
            r.bind_texture(cmd, d.texture);
            texture = Some(d.texture);
        }
        if bound.is_none_or(|(group, _)| group != d.group) {
            let pipeline = pipeline_of(&d.group)?;
            if bound.is_none_or(|(_, p)| !std::ptr::eq(p, pipeline)) {
                cmd.bind_pipeline(pipeline);
                cmd.push(pipeline, &call.push);
            }
            bound = Some((d.group, pipeline));
        }
        if !by_instance {
            r.bind_records(cmd, d.object, call.view);
        }
        let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
        cmd.set_faces(d.group.two_sided || culling == Culling::None, clockwise);
        // SAFETY: `d` comes from the packet of the scene whose buffers are bound: its range
        // and base vertex are where `SceneData::new` packed the object's mesh, whose
        // indices name its own vertices (`plan/scene_data.rs`), and `d.object` indexes the
        // packet's objects, which the frame's storage buffer holds (in every frame that
        // draws by instance: submit.rs).
        unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
    }
    Ok(())
}

/// T2-T4: the view's transparent draws in their order, each with its own pipeline (its
/// equation), its triangles (the mesh's, or the frame's sorted list's) and, where the
/// preset blends with it, its blend constant.
fn transparent(
    cmd: &Cmd,
    call: &DrawCall,
    keys: &PassKeys,
    packet: &FramePacket,
    r: &FrameResources,
) -> Result<()> {
    let view_front = packet.views[call.view as usize].front_face;
    cmd.bind_vertex_buffer(&r.scene.vertices);
    let mut bound_indices: Option<bool> = None;
    let mut bound: Option<*const Pipeline> = None;
    let mut texture = None;
    for t in call.geometry.transparent(packet, call.view) {
        let sorted = t.sorted_first.is_some();
        if bound_indices != Some(sorted) {
            cmd.bind_index_buffer(match sorted {
                true => r.sorted_indices,
                false => &r.scene.indices,
            });
            bound_indices = Some(sorted);
        }
        let d = &t.draw;
        let key = keys.key(call, Some(&d.group), Some(&t.blend));
        // The constant only where the draw's blend reads it (not T2 per pixel).
        let blended = key.fixed.state().blend.uses_constant();
        let pipeline = r.pipelines.get(&key)?;
        if bound != Some(pipeline as *const Pipeline) {
            cmd.bind_pipeline(pipeline);
            bound = Some(pipeline);
        }
        let push = Push {
            sorted_triangles: t.sorted_first.map_or(0, |k| k + 1),
            ..call.push
        };
        cmd.push(pipeline, &push);
        r.bind_records(cmd, d.object, call.view);
        if texture != Some(d.texture) {
            r.bind_texture(cmd, d.texture);
            texture = Some(d.texture);
        }
        let clockwise = d.mirrored != (view_front == FrontFace::Clockwise);
        cmd.set_faces(d.group.two_sided, clockwise);
        if blended {
            cmd.set_blend_constants(t.blend.constant);
        }
        // SAFETY: the range is the object's in the scene's index buffer, or (sorted) the
        // frame's sorted list's, which holds the same triangles of the same mesh
        // (`plan/transparency.rs`), both bound above; the base vertex is where the mesh's
        // vertices were packed, and `d.object` indexes the frame's objects.
        unsafe { cmd.draw_indexed(d.index_count, d.first_index, d.base_vertex, d.object) };
    }
    Ok(())
}
