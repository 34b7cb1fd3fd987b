//! The wgpu backend's execution of a frame plan: each step becomes one render pass (or a
//! copy; T4's peeling three per layer), as `render/execute.rs` does for ash: the forward
//! steps are recorded here, the others in `passes/`.

use super::frame::{Frame, SceneBuffers};
use super::layouts::Layouts;
use super::passes;
use super::pipelines::{Key, Pass, Pipelines};
use super::stencil;
use super::timestamps::Timestamps;
use crate::codes::Shading;
use crate::plan::{
    Draw, DrawGroup, FramePacket, FramePlan, FrontFace, LightSet, OutputVariant, Push, Step,
    StepName, Surfaces, Variant, CAMERA_VIEW,
};

/// What every pass of a frame binds.
pub struct Bound<'a> {
    pub layouts: &'a Layouts,
    pub scene: &'a SceneBuffers,
    pub frame: &'a Frame,
    /// `DrawData::Instanced`: the draws read their records by instance (scene.glsl), set 3
    /// is bound once per pass for the view.
    pub instanced: bool,
    /// D3's welded caster vertices (`VolumeGeometry::vertices`), when a light has volumes.
    pub volume_vertices: Option<&'a wgpu::Buffer>,
}

/// The scene's depth-stencil attachment: cleared (depth 1, stencil 0) or loaded.
pub(super) fn depth_attachment(
    view: &wgpu::TextureView,
    clear: bool,
    stencil: bool,
) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    let load = |v| match clear {
        true => wgpu::LoadOp::Clear(v),
        false => wgpu::LoadOp::Load,
    };
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: load(1.0),
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: stencil.then_some(wgpu::Operations {
            load: match clear {
                true => wgpu::LoadOp::Clear(0),
                false => wgpu::LoadOp::Load,
            },
            store: wgpu::StoreOp::Store,
        }),
    }
}

/// A colour attachment, cleared to `clear` or loaded, and stored.
pub(super) fn color(
    view: &wgpu::TextureView,
    clear: Option<[f64; 4]>,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: match clear {
                Some([r, g, b, a]) => wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                None => wgpu::LoadOp::Load,
            },
            store: wgpu::StoreOp::Store,
        },
    })
}

/// Records every step of `plan` into `encoder`, with a
/// timestamp before the first and after each (named as the step) into `timestamps`.
#[allow(clippy::too_many_arguments)]
pub fn record(
    device: &wgpu::Device,
    encoder: &mut wgpu::CommandEncoder,
    pipelines: &mut Pipelines,
    b: &Bound,
    plan: &FramePlan,
    packet: &FramePacket,
    background_code: [u32; 4],
    mut timestamps: Option<&mut Timestamps>,
) {
    let f = b.frame;
    let output = packet.output();
    let bg = output.background;
    let depth_view = f.depth.create_view(&Default::default());
    let stencil = plan.needs_stencil();
    let samples = output.samples;
    let output_variant = OutputVariant::of(&output);
    let mut pipeline_of = |key| {
        pipelines
            .get(device, b.layouts, key, output_variant)
            .clone()
    };
    // A reflected view draws into the reflection target where the mirror bit is set, the
    // camera's into the HDR target.
    let in_mirror = |view: u32| packet.views[view as usize].in_mirror;
    let hdr_of = |view: u32| {
        match in_mirror(view) {
            true => f.reflection.as_ref().expect("a reflection target"),
            false => f.hdr.as_ref().expect("an HDR target"),
        }
        .create_view(&Default::default())
    };
    if let Some(t) = timestamps.as_deref_mut() {
        t.mark(encoder, "start");
    }
    for step in &plan.steps {
        let label = StepName(step, packet).to_string();
        match *step {
            Step::ShadowMap { job } => {
                let j = &packet.layer_jobs[job];
                let layer = f.atlas.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(&label),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: job as u32,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(&label),
                    color_attachments: &[],
                    depth_stencil_attachment: Some(depth_attachment(&layer, true, false)),
                    ..Default::default()
                });
                // The layer's map is the atlas's top-left `size` texels.
                pass.set_viewport(0.0, 0.0, j.size as f32, j.size as f32, 0.0, 1.0);
                pass.set_scissor_rect(0, 0, j.size, j.size);
                let pipeline = pipeline_of(Key::fixed(Pass::ShadowDepth, samples));
                let casters = packet.draws.iter().filter(|d| d.casts_shadows);
                draw_objects(
                    &mut pass,
                    b,
                    j.view,
                    casters,
                    &mut |_| pipeline.clone(),
                    Push::default(),
                    true,
                );
            }
            Step::ForwardEncoded { view, lights } => {
                let target = f.encoded.create_view(&Default::default());
                let code = background_code.map(f64::from);
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(&label),
                    color_attachments: &[color(&target, Some(code))],
                    depth_stencil_attachment: Some(depth_attachment(&depth_view, true, stencil)),
                    ..Default::default()
                });
                let push = Push {
                    first_light: lights.map_or(0, |s| s.first),
                    light_count: lights.map_or(0, |s| s.count),
                    ..Push::default()
                };
                let front = packet.views[view as usize].front_face;
                let mut of = |d: &Draw| {
                    pipeline_of(Key {
                        variant: Some(lit_variant(lights.as_ref(), d, output_variant)),
                        ..scene_key(Pass::ForwardEncoded, d, front, 1)
                    })
                };
                draw_objects(
                    &mut pass,
                    b,
                    view,
                    packet.draws.iter(),
                    &mut of,
                    push,
                    false,
                );
            }
            Step::DepthAmbient { view, gbuffer } => {
                let hdr = hdr_of(view);
                let clear = [bg.x, bg.y, bg.z, 1.0].map(f64::from);
                // Background pixels of the G-buffer keep zeros, never read (deferred steps
                // test depth).
                let surfaces: Vec<_> = match (gbuffer, &f.gbuffer) {
                    (true, Some(g)) => g
                        .iter()
                        .map(|t| t.create_view(&Default::default()))
                        .collect(),
                    _ => vec![],
                };
                let mut colors = vec![color(&hdr, Some(clear))];
                colors.extend(surfaces.iter().map(|v| color(v, Some([0.0; 4]))));
                // A reflected view keeps the depth and stencil the mirror's mark left.
                let mirrored = in_mirror(view);
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(&label),
                    color_attachments: &colors,
                    depth_stencil_attachment: Some(depth_attachment(
                        &depth_view,
                        !mirrored,
                        stencil,
                    )),
                    ..Default::default()
                });
                let front = packet.views[view as usize].front_face;
                let depth_pass = match gbuffer {
                    true => Pass::GBuffer,
                    false => Pass::DepthAmbient,
                };
                pass.set_stencil_reference(stencil::reference(depth_pass, mirrored));
                let mut of = |d: &Draw| {
                    pipeline_of(Key {
                        in_mirror: mirrored,
                        ..scene_key(depth_pass, d, front, samples)
                    })
                };
                draw_objects(
                    &mut pass,
                    b,
                    view,
                    packet.draws_of(view).iter(),
                    &mut of,
                    Push::default(),
                    false,
                );
            }
            Step::StencilVolumes {
                volume_light,
                view,
                clear_first,
                scissor,
            } => {
                let light = &packet.volume_lights[volume_light];
                passes::volumes::record(
                    encoder,
                    &mut pipeline_of,
                    b,
                    &passes::volumes::Volumes {
                        light,
                        gpu_light: packet.gpu_light[light.scene_light],
                    },
                    &passes::volumes::Target {
                        view,
                        view_front: packet.views[view as usize].front_face,
                        samples,
                        clear_first,
                        scissor,
                    },
                    &label,
                );
            }
            Step::StencilPlanar {
                planar_light,
                view,
                clear_first,
            } => {
                let light = &packet.planar_lights[planar_light];
                passes::planar::record(
                    encoder,
                    &mut pipeline_of,
                    b,
                    &passes::planar::Planar {
                        light,
                        gpu_light: packet.gpu_light[light.scene_light],
                        draws: packet.draws_of(view),
                        casters: &packet.draws,
                        ordinal: packet.scene_view_ordinal(view),
                        clip: packet.planar_clip,
                        lift: packet.planar_lift,
                    },
                    &passes::volumes::Target {
                        view,
                        view_front: packet.views[view as usize].front_face,
                        samples,
                        clear_first,
                        scissor: None,
                    },
                    &label,
                );
            }
            // In a reflected view the whole reflection target is darkened where counted (ash
            // does the same: only the mirror's pixels are composited).
            Step::DarkenPlanar { view, .. } => {
                let hdr = hdr_of(view);
                passes::planar::darken(encoder, &mut pipeline_of, b, &hdr, samples, &label);
            }
            Step::MarkMirror { mirror } => passes::mirror::mark(
                encoder,
                &mut pipeline_of,
                b,
                &packet.mirrors[mirror].draw,
                samples,
                &label,
            ),
            Step::CompositeMirror { mirror } => {
                let hdr = hdr_of(CAMERA_VIEW);
                passes::mirror::composite(
                    encoder,
                    &mut pipeline_of,
                    b,
                    &packet.mirrors[mirror].draw,
                    packet.has_transparency(),
                    &hdr,
                    samples,
                    &label,
                );
            }
            Step::Lighting {
                view,
                lights,
                surfaces: Surfaces::Deferred,
                stencilled,
                scissor,
                ..
            } => passes::deferred::lighting(
                encoder,
                &mut pipeline_of,
                b,
                &lights,
                &passes::deferred::Target {
                    hdr: &hdr_of(view),
                    view,
                    in_mirror: in_mirror(view),
                    stencilled,
                    scissor,
                    variant: Variant::new(Some(&lights), &packet.draw_groups, output_variant),
                },
                &label,
            ),
            Step::Lighting {
                view,
                lights,
                stencilled,
                scissor,
                ..
            } => {
                let hdr = hdr_of(view);
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(&label),
                    color_attachments: &[color(&hdr, None)],
                    depth_stencil_attachment: Some(depth_attachment(&depth_view, false, stencil)),
                    ..Default::default()
                });
                if let Some([x, y, w, h]) = scissor {
                    pass.set_scissor_rect(x, y, w, h);
                }
                let push = Push {
                    first_light: lights.first,
                    light_count: lights.count,
                    ..Push::default()
                };
                let front = packet.views[view as usize].front_face;
                let lighting = Pass::ForwardLighting { stencilled };
                let mirrored = in_mirror(view);
                pass.set_stencil_reference(stencil::reference(lighting, mirrored));
                let mut of = |d: &Draw| {
                    pipeline_of(Key {
                        in_mirror: mirrored,
                        variant: Some(lit_variant(Some(&lights), d, output_variant)),
                        ..scene_key(lighting, d, front, samples)
                    })
                };
                draw_objects(
                    &mut pass,
                    b,
                    view,
                    packet.draws_of(view).iter(),
                    &mut of,
                    push,
                    false,
                );
            }
            Step::Transparency {
                view,
                lights,
                peel_layers,
            } => passes::transparency::record(
                encoder,
                &mut pipeline_of,
                b,
                &passes::transparency::Transparent {
                    draws: packet.transparent_of(view),
                    lights,
                    view,
                    view_front: packet.views[view as usize].front_face,
                    in_mirror: in_mirror(view),
                    samples,
                    output: output_variant,
                },
                &hdr_of(view),
                peel_layers,
                &label,
            ),
            Step::Encode {
                lights: Some(lights),
            } => passes::deferred::encode(
                encoder,
                &mut pipeline_of,
                b,
                &lights,
                Variant::new(Some(&lights), &packet.draw_groups, output_variant),
                background_code,
                &label,
            ),
            Step::Encode { lights: None } => {
                let target = f.encoded.create_view(&Default::default());
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(&label),
                    color_attachments: &[color(&target, None)],
                    ..Default::default()
                });
                bind_frame(&mut pass, b, false);
                pass.set_bind_group(2, &f.sets.targets_set, &[]);
                pass.set_bind_group(3, &f.sets.draw_set, &[0, CAMERA_VIEW * f.view_stride]);
                pass.set_pipeline(&pipeline_of(Key::fixed(Pass::Encode, samples)));
                pass.set_immediates(0, bytemuck::bytes_of(&Push::default()));
                pass.draw(0..3, 0..1);
            }
            // The counts of the 1-sample depth-stencil (a `--debug stencil` frame has 1).
            Step::ReadStencil => encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &f.depth,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::StencilOnly,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: f.stencil_readback.as_ref().expect("a stencil readback"),
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(f.stencil_row),
                        rows_per_image: None,
                    },
                },
                f.depth.size(),
            ),
            Step::Readback => encoder.copy_texture_to_buffer(
                f.encoded.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &f.readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(f.padded_row),
                        rows_per_image: None,
                    },
                },
                f.encoded.size(),
            ),
        }
        if let Some(t) = timestamps.as_deref_mut() {
            t.mark(encoder, label);
        }
    }
}

/// A scene step's pipeline for draw `d`: its shading's (and texture's) build, back faces culled unless the
/// surface is two-sided, the winding that faces the view flipped for a mirrored object or
/// a clockwise view (as `draw_objects` in render/passes/mod.rs sets it dynamically).
pub(super) fn scene_key(pass: Pass, d: &Draw, view_front: FrontFace, samples: u32) -> Key {
    Key {
        samples,
        pass,
        // A textured surface finds its texture coordinates through its triangle too.
        triangles: d.group.shading != Shading::Phong || d.group.textured,
        cull: !d.group.two_sided,
        clockwise: d.mirrored != (view_front == FrontFace::Clockwise),
        in_mirror: false,
        variant: None,
    }
}

/// The constants a lit pass takes for draw `d` under `lights` (none: the ambient term
/// alone): its surface's models, as the ash backend's forward steps (render/pipelines/lit.rs).
pub(super) fn lit_variant(lights: Option<&LightSet>, d: &Draw, output: OutputVariant) -> Variant {
    Variant::new(lights, std::slice::from_ref(&d.group), output)
}

/// Sets 0, 1 (`shadow`: without the atlas), 2 (without the HDR target) and 4 (untextured).
pub(super) fn bind_frame(pass: &mut wgpu::RenderPass, b: &Bound, shadow: bool) {
    pass.set_bind_group(0, &b.scene.set, &[]);
    let frame = match shadow {
        true => &b.frame.sets.shadow_frame_set,
        false => &b.frame.sets.frame_set,
    };
    pass.set_bind_group(1, frame, &[]);
    pass.set_bind_group(2, &b.frame.sets.scene_targets_set, &[]);
    pass.set_bind_group(4, &b.layouts.no_texture, &[]);
}

/// Draws `draws` seen from `view`, one indexed draw each with the pipeline `pipeline_of`
/// gives it (which must depend on its group and `mirrored` alone), of instance `object`
/// (which finds the object's record in the instanced builds), or with its object's record
/// bound at its dynamic offset of set 3.
pub(super) fn draw_objects<'p>(
    pass: &mut wgpu::RenderPass,
    b: &Bound,
    view: u32,
    draws: impl Iterator<Item = &'p Draw>,
    pipeline_of: &mut dyn FnMut(&Draw) -> wgpu::RenderPipeline,
    push: Push,
    shadow: bool,
) {
    bind_frame(pass, b, shadow);
    pass.set_vertex_buffer(0, b.scene.vertices.slice(..));
    pass.set_index_buffer(b.scene.indices.slice(..), wgpu::IndexFormat::Uint32);
    let f = b.frame;
    if b.instanced {
        // Only the view's offset counts: the records are read by instance.
        pass.set_bind_group(3, &f.sets.draw_set, &[0, view * f.view_stride]);
    }
    // Pipeline and texture are set only when they change, as the ash backend does: on
    // lavapipe each bind of a pipeline costs the draw that follows milliseconds, even when
    // it is the pipeline already bound.
    // A draw's pipeline follows from its group and winding alone, so it is looked up (a
    // hash of its key and variant) once per run of draws that share them, as the ash
    // backend's draw_objects does.
    let mut bound: Option<((DrawGroup, bool), wgpu::RenderPipeline)> = None;
    let mut texture = None;
    for d in draws {
        let same = (d.group, d.mirrored);
        if bound.as_ref().is_none_or(|(s, _)| *s != same) {
            let pipeline = pipeline_of(d);
            if bound.as_ref().is_none_or(|(_, p)| *p != pipeline) {
                pass.set_pipeline(&pipeline);
                pass.set_immediates(0, bytemuck::bytes_of(&push));
            }
            bound = Some((same, pipeline));
        }
        if !b.instanced {
            pass.set_bind_group(
                3,
                &f.sets.draw_set,
                &[d.object * f.draw_stride, view * f.view_stride],
            );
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
