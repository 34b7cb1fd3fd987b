//! The wgpu backend's translation of a frame plan, as `render/execute.rs` is the ash
//! backend's: each step's passes (`plan/pass.rs`) become render passes (their attachments,
//! the bind groups of what they sample), each draw call the commands of its geometry, each
//! copy a copy to its readback buffer; a timestamp named as the step follows its passes.
//! Barriers are wgpu's own.

use super::frame::{Frame, SceneBuffers};
use super::layouts::Layouts;
use super::pipelines::{Key, Pipelines};
use super::timestamps::Timestamps;
use crate::plan::{
    Attachment, Culling, Draw, DrawCall, DrawGroup, FramePacket, FramePlan, FrontFace, Geometry,
    Load, Pass, PassKeys, Push, Readback, StepName, Target, TargetSize, VolumePush, Work,
};
use crate::{Error, Result};
use std::ops::Range;

/// What every pass of a frame binds.
pub struct Bound<'a> {
    pub layouts: &'a Layouts,
    pub scene: &'a SceneBuffers,
    pub frame: &'a Frame,
    /// `DrawData::Instanced`: the scene's draws read their records by instance
    /// (scene.glsl), set 3 is bound once per call for the view.
    pub instanced: bool,
    /// D3's welded caster vertices (`VolumeGeometry::vertices`), when a light has volumes.
    pub volume_vertices: Option<&'a wgpu::Buffer>,
    pub size: TargetSize,
}

impl Bound<'_> {
    /// The texture of `target`: the plan made sure the frame's targets have it.
    fn texture(&self, target: Target) -> Result<&wgpu::Texture> {
        let f = self.frame;
        match target {
            Target::Hdr => f.hdr.as_ref(),
            Target::Reflection => f.reflection.as_ref(),
            Target::Encoded => Some(&f.encoded),
            Target::GBufferA => f.gbuffer.as_ref().map(|g| &g[0]),
            Target::GBufferB => f.gbuffer.as_ref().map(|g| &g[1]),
            Target::Depth => Some(&f.depth),
            Target::Peel => f.peel.as_ref(),
            Target::LayerCount => f.layer_counts.as_ref(),
            Target::GlassDepth => f.glass_depth.as_ref(),
            Target::GlassLit => Some(&f.glass_lit),
            Target::Atlas => Some(&f.atlas),
            Target::Linear => f.linear.as_ref(),
        }
        .ok_or_else(|| Error::Unsupported(format!("the frame's targets have no {target:?}")))
    }

    /// The view a pass attaches: the whole texture, or one layer of the atlas.
    fn view(&self, a: &Attachment) -> Result<wgpu::TextureView> {
        let texture = self.texture(a.target)?;
        Ok(match a.layer {
            Some(layer) => texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            }),
            None => texture.create_view(&Default::default()),
        })
    }

    /// Set 2 of a pass that samples `reads`: each bind group holds stand-ins where its
    /// images may be attached.
    fn targets_set(&self, reads: &[Target]) -> &wgpu::BindGroup {
        let s = &self.frame.sets;
        let reads = |t| reads.contains(&t);
        if reads(Target::Hdr) {
            &s.targets_set
        } else if reads(Target::GBufferA) {
            &s.gbuffer_targets_set
        } else if reads(Target::Reflection) {
            &s.reflection_targets_set
        } else if reads(Target::Peel) {
            &s.peel_targets_set
        } else if reads(Target::GlassLit) {
            &s.glass_targets_set
        } else {
            &s.scene_targets_set
        }
    }

    /// Set 3: object `object`'s record and view `view`'s.
    fn bind_records(&self, pass: &mut wgpu::RenderPass, object: u32, view: u32) {
        let f = self.frame;
        let offsets = [object * f.draw_stride, view * f.view_stride];
        pass.set_bind_group(3, &f.sets.draw_set, &offsets);
    }
}

fn store(keep: bool) -> wgpu::StoreOp {
    match keep {
        true => wgpu::StoreOp::Store,
        false => wgpu::StoreOp::Discard,
    }
}

/// Records the steps `steps` of `plan` (their `works`) into `encoder`, with a timestamp
/// after each (named as the step), and before the frame's first, into `timestamps`.
pub fn record(
    encoder: &mut wgpu::CommandEncoder,
    pipelines: &Pipelines,
    b: &Bound,
    plan: &FramePlan,
    (works, steps): (&[Vec<Work>], Range<usize>),
    packet: &FramePacket,
    mut timestamps: Option<&mut Timestamps>,
) -> Result<()> {
    if let (Some(t), 0) = (timestamps.as_deref_mut(), steps.start) {
        t.mark(encoder, "start");
    }
    for (step, works) in plan.steps[steps.clone()].iter().zip(&works[steps]) {
        let label = StepName(step, packet).to_string();
        for work in works {
            match work {
                Work::Render(p) => render(encoder, pipelines, b, p, packet, &label)?,
                Work::Copy { from, to, .. } => copy(encoder, b, *from, *to)?,
            }
        }
        if let Some(t) = timestamps.as_deref_mut() {
            t.mark(encoder, label);
        }
    }
    Ok(())
}

/// A copy to the host: the encoded image's rows, or the stencil's counts (of the 1-sample
/// depth-stencil: a `--debug stencil` frame has 1).
fn copy(encoder: &mut wgpu::CommandEncoder, b: &Bound, from: Target, to: Readback) -> Result<()> {
    let f = b.frame;
    let texture = b.texture(from)?;
    let (buffer, row, aspect) = match to {
        Readback::Encoded => (&f.readback, f.padded_row, wgpu::TextureAspect::All),
        Readback::Stencil => (
            f.stencil_readback
                .as_ref()
                .ok_or_else(|| Error::Unsupported("no stencil readback buffer".into()))?,
            f.stencil_row,
            wgpu::TextureAspect::StencilOnly,
        ),
        Readback::LayerCounts => (
            f.count_readback
                .as_ref()
                .ok_or_else(|| Error::Unsupported("no layer-count readback buffer".into()))?,
            f.count_row,
            wgpu::TextureAspect::All,
        ),
        Readback::Linear => (
            f.linear_readback
                .as_ref()
                .ok_or_else(|| Error::Unsupported("no linear readback buffer".into()))?,
            f.linear_row,
            wgpu::TextureAspect::All,
        ),
    };
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect,
        },
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: None,
            },
        },
        texture.size(),
    );
    Ok(())
}

fn render(
    encoder: &mut wgpu::CommandEncoder,
    pipelines: &Pipelines,
    b: &Bound,
    p: &Pass,
    packet: &FramePacket,
    label: &str,
) -> Result<()> {
    let color_views = p
        .colors
        .iter()
        .map(|a| b.view(a))
        .collect::<Result<Vec<_>>>()?;
    let colors: Vec<_> = p
        .colors
        .iter()
        .zip(&color_views)
        .map(|(a, view)| {
            let load = match a.load {
                Load::Color([r, g, b, a]) => wgpu::LoadOp::Clear(wgpu::Color {
                    r: r as f64,
                    g: g as f64,
                    b: b as f64,
                    a: a as f64,
                }),
                Load::Uint(c) => {
                    let [r, g, b, a] = c.map(f64::from);
                    wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a })
                }
                _ => wgpu::LoadOp::Load,
            };
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: store(a.store),
                },
            })
        })
        .collect();
    let depth_view = p.depth.as_ref().map(|a| b.view(a)).transpose()?;
    let depth = p.depth.as_ref().zip(depth_view.as_ref()).map(|(a, view)| {
        let (depth, stencil) = match a.load {
            Load::DepthStencil { depth, stencil } => {
                (wgpu::LoadOp::Clear(depth), wgpu::LoadOp::Clear(stencil))
            }
            _ => (wgpu::LoadOp::Load, wgpu::LoadOp::Load),
        };
        let has_stencil = a.target.format(&b.size) == crate::plan::Format::DepthStencil;
        wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: depth,
                store: store(a.store),
            }),
            stencil_ops: has_stencil.then_some(wgpu::Operations {
                load: stencil,
                store: store(a.store),
            }),
        }
    });
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &colors,
        depth_stencil_attachment: depth,
        ..Default::default()
    });
    if let Some(n) = p.area {
        pass.set_viewport(0.0, 0.0, n as f32, n as f32, 0.0, 1.0);
        pass.set_scissor_rect(0, 0, n, n);
    }
    if let Some([x, y, w, h]) = p.scissor {
        pass.set_scissor_rect(x, y, w, h);
    }
    // Set 1 without the atlas where a pass writes it (no bind group of a pass may hold an
    // attachment).
    let f = b.frame;
    pass.set_bind_group(0, &b.scene.set, &[]);
    let frame_set = match p.attaches(Target::Atlas) {
        true => &f.sets.shadow_frame_set,
        false => &f.sets.frame_set,
    };
    pass.set_bind_group(1, frame_set, &[]);
    pass.set_bind_group(2, b.targets_set(&p.reads), &[]);
    pass.set_bind_group(4, &b.layouts.no_texture, &[]);
    let keys = PassKeys::of(p, packet, &b.size);
    for call in &p.draws {
        draw(&mut pass, pipelines, b, call, &keys, packet)?;
    }
    Ok(())
}

/// The wgpu key of a draw of `call` (its group and winding: cull mode and front face are
/// pipeline state here, dynamic state for ash).
pub(super) fn draw_key(
    keys: &PassKeys,
    call: &DrawCall,
    culling: Culling,
    view_front: FrontFace,
    d: Option<(&Draw, Option<&crate::plan::TransparentBlend>)>,
) -> Key {
    match d {
        Some((d, blend)) => Key {
            plan: keys.key(call, Some(&d.group), blend),
            cull: culling == Culling::BackFaces && !d.group.two_sided,
            clockwise: d.mirrored != (view_front == FrontFace::Clockwise),
        },
        None => Key {
            plan: keys.key(call, None, None),
            cull: false,
            clockwise: false,
        },
    }
}

fn draw(
    pass: &mut wgpu::RenderPass,
    pipelines: &Pipelines,
    b: &Bound,
    call: &DrawCall,
    keys: &PassKeys,
    packet: &FramePacket,
) -> Result<()> {
    let state = call.fixed.state();
    let view_front = packet.views[call.view as usize].front_face;
    if let Some(s) = state.stencil {
        pass.set_stencil_reference(s.reference);
    }
    let f = b.frame;
    match call.geometry {
        Geometry::FullScreen { record } => {
            let pipeline = pipelines.get(&draw_key(keys, call, state.culling, view_front, None))?;
            b.bind_records(pass, record, call.view);
            pass.set_pipeline(pipeline);
            pass.set_immediates(0, bytemuck::bytes_of(&call.push));
            pass.draw(0..3, 0..1);
        }
        Geometry::Objects(list) => {
            pass.set_vertex_buffer(0, b.scene.vertices.slice(..));
            pass.set_index_buffer(b.scene.indices.slice(..), wgpu::IndexFormat::Uint32);
            if b.instanced {
                // Only the view's offset counts: the records are read by instance.
                b.bind_records(pass, 0, call.view);
            }
            // Pipeline and texture are set only when they change, as the ash backend does:
            // on lavapipe each bind of a pipeline costs the draw that follows milliseconds,
            // even when it is the pipeline already bound. A draw's pipeline follows from its
            // group and winding alone, so it is looked up once per run that shares them.
            let mut bound: Option<((DrawGroup, bool), &wgpu::RenderPipeline)> = None;
            let mut texture = None;
            for d in list.iter(packet) {
                let same = (d.group, d.mirrored);
                if bound.is_none_or(|(s, _)| s != same) {
                    let key = draw_key(keys, call, state.culling, view_front, Some((d, None)));
                    let pipeline = pipelines.get(&key)?;
                    if bound.is_none_or(|(_, p)| p != pipeline) {
                        pass.set_pipeline(pipeline);
                        pass.set_immediates(0, bytemuck::bytes_of(&call.push));
                    }
                    bound = Some((same, pipeline));
                }
                if !b.instanced {
                    b.bind_records(pass, d.object, call.view);
                }
                // Set 4: the draw's kd texture (the stand-in when it has none).
                if texture != Some(d.texture) {
                    pass.set_bind_group(4, &b.scene.texture_sets[d.texture as usize], &[]);
                    texture = Some(d.texture);
                }
                let first = d.first_index;
                pass.draw_indexed(
                    first..first + d.index_count,
                    d.base_vertex,
                    d.object..d.object + 1,
                );
            }
        }
        Geometry::Volumes { volume_light } => {
            let light = &packet.volume_lights[volume_light];
            let vertices = b.volume_vertices.ok_or_else(|| {
                Error::Unsupported("a volume step without the scene's volume vertices".into())
            })?;
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.set_index_buffer(f.volume_indices.slice(..), wgpu::IndexFormat::Uint32);
            let push = VolumePush::new(call.push.first_light, light.far_plane);
            let mut bound: Option<&wgpu::RenderPipeline> = None;
            for d in &light.draws {
                // Both faces count, so none is culled; a mirroring model (or view) flips
                // which winding is the front one.
                let key = Key {
                    clockwise: d.mirrored != (view_front == FrontFace::Clockwise),
                    ..draw_key(keys, call, state.culling, view_front, None)
                };
                let pipeline = pipelines.get(&key)?;
                if bound != Some(pipeline) {
                    pass.set_pipeline(pipeline);
                    pass.set_immediates(0, bytemuck::bytes_of(&push));
                    bound = Some(pipeline);
                }
                b.bind_records(pass, d.object, call.view);
                let first = d.first_index;
                pass.draw_indexed(
                    first..first + d.index_count,
                    d.base_vertex,
                    d.object..d.object + 1,
                );
            }
        }
        Geometry::Transparent { .. } => {
            // Each draw's record at its dynamic offset in both draw-data modes (the
            // transparent programs take the plain builds).
            pass.set_vertex_buffer(0, b.scene.vertices.slice(..));
            let blended = state.blend.uses_constant();
            let mut bound_indices = None;
            let mut bound: Option<&wgpu::RenderPipeline> = None;
            for t in call.geometry.transparent(packet, call.view) {
                let sorted = t.sorted_first.is_some();
                if bound_indices != Some(sorted) {
                    let indices = match sorted {
                        true => &f.sorted_indices,
                        false => &b.scene.indices,
                    };
                    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                    bound_indices = Some(sorted);
                }
                let d = &t.draw;
                let key = draw_key(
                    keys,
                    call,
                    state.culling,
                    view_front,
                    Some((d, Some(&t.blend))),
                );
                let pipeline = pipelines.get(&key)?;
                if bound != Some(pipeline) {
                    pass.set_pipeline(pipeline);
                    bound = Some(pipeline);
                }
                let push = Push {
                    sorted_triangles: t.sorted_first.map_or(0, |k| k + 1),
                    ..call.push
                };
                pass.set_immediates(0, bytemuck::bytes_of(&push));
                b.bind_records(pass, d.object, call.view);
                pass.set_bind_group(4, &b.scene.texture_sets[d.texture as usize], &[]);
                if blended {
                    let [r, g, bl, a] = t.blend.constant.map(f64::from);
                    pass.set_blend_constant(wgpu::Color { r, g, b: bl, a });
                }
                let first = d.first_index;
                pass.draw_indexed(
                    first..first + d.index_count,
                    d.base_vertex,
                    d.object..d.object + 1,
                );
            }
        }
    }
    Ok(())
}
