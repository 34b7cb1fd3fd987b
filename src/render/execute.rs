//! The ash backend's execution of a frame plan: each step of `plan::FramePlan` becomes one
//! pass (`passes/`) given exactly the resources it draws with, and one timestamp named as
//! the step. Nothing here decides what a frame draws: the plan did.

use super::frames::RecordStrides;
use super::passes::{
    self, depth_ambient, encode::DeferredLights, lighting, shadow_volume::Volumes, DrawRecords,
    Geometry,
};
use super::pipelines::{LitPass, OutputVariant, Pipelines, Variant};
use super::resources::{SceneBuffers, Targets, VolumeBuffers};
use crate::codes::Shading;
use crate::plan::{
    DrawGroup, FramePacket, FramePlan, LightSet, Step, StepName, Surfaces, TransparentDraw,
};
use crate::vk::{Buffer, Cmd, DescriptorSet, Image, PipelineLayout, Timestamps};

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
    pub atlas: &'a Image,
    pub readback: Option<&'a Buffer>,
    pub stencil_readback: Option<&'a Buffer>,
    /// The encoded background, for targets cleared to it.
    pub background_code: [u32; 4],
}

pub fn record(
    cmd: &Cmd,
    plan: &FramePlan,
    packet: &FramePacket,
    r: &FrameResources,
    timestamps: &mut Timestamps,
) {
    timestamps.reset(cmd);
    timestamps.mark(cmd, "start");
    cmd.bind_sets(r.layout, &[&r.scene.set, r.frame_set, &r.targets.set]);
    let records = DrawRecords {
        layout: r.layout,
        set: r.draw_set,
        strides: r.strides,
        textures: &r.scene.texture_sets,
    };
    // Untextured: every pipeline's layout has set 4, and a set its shaders may use must be
    // bound even where they never sample it. Textured draws rebind it (`draw_objects`).
    records.bind_texture(cmd, 0);
    let samples = packet.output().samples;
    let output = OutputVariant::of(&packet.output());
    let fixed = r.pipelines.fixed(samples, output);
    let geometry = Geometry {
        vertices: &r.scene.vertices,
        indices: &r.scene.indices,
    };
    let t = r.targets;
    let groups = &packet.draw_groups;
    let mirror_pipelines = r.pipelines.mirror(samples, output);
    // A reflected view draws into the reflection target, the camera's into the HDR one.
    let in_mirror = |view: u32| packet.views[view as usize].in_mirror;
    let hdr_of = |view: u32| match in_mirror(view) {
        true => t.reflection.as_ref().expect("a reflection target"),
        false => &t.hdr,
    };
    // A forward step draws each object with the variant of its (BRDF, shading) group.
    let pipelines = r.pipelines;
    let per_group = move |pass: LitPass, lights: Option<LightSet>| {
        move |g: &DrawGroup| {
            pipelines.lit(
                pass,
                Variant::new(lights.as_ref(), std::slice::from_ref(g), output),
            )
        }
    };
    let mut first_layer = true;
    for step in &plan.steps {
        match step {
            Step::ShadowMap { job } => {
                passes::shadow_map::record(
                    cmd,
                    &records,
                    &r.pipelines.shadow_depth,
                    geometry,
                    &packet.draws,
                    r.atlas,
                    *job as u32,
                    &packet.layer_jobs[*job],
                    first_layer,
                );
                first_layer = false;
            }
            Step::DepthAmbient { view, gbuffer } => {
                let (depth_ambient, gbuffers) = match in_mirror(*view) {
                    true => {
                        let m = mirror_pipelines.expect("mirror pipelines");
                        (&m.depth_ambient, &m.gbuffer)
                    }
                    false => (&fixed.depth_ambient, &fixed.gbuffer),
                };
                let pipeline_of = |g: &DrawGroup| match (gbuffer, gbuffers) {
                    (true, Some([phong, _])) if g.shading == Shading::Phong => phong,
                    (true, Some([_, triangles])) => triangles,
                    _ => depth_ambient,
                };
                let bg = packet.output().background;
                depth_ambient::record(
                    cmd,
                    &records,
                    &pipeline_of,
                    geometry,
                    packet.draws_of(*view),
                    *view,
                    packet.views[*view as usize].front_face,
                    &depth_ambient::Outputs {
                        hdr: hdr_of(*view),
                        depth: &t.depth,
                        gbuffer: t.gbuffer.as_ref().filter(|_| *gbuffer),
                        background: [bg.x, bg.y, bg.z, 1.0],
                        in_mirror: in_mirror(*view),
                    },
                );
            }
            Step::ForwardEncoded { view, lights } => passes::forward_encoded::record(
                cmd,
                &records,
                &per_group(LitPass::ForwardEncoded, *lights),
                geometry,
                &packet.draws,
                *view,
                packet.views[*view as usize].front_face,
                lights.as_ref(),
                &t.encoded,
                &t.depth,
                r.atlas,
                r.background_code,
            ),
            Step::StencilVolumes {
                volume_light,
                view,
                clear_first,
                scissor,
            } => {
                let light = &packet.volume_lights[*volume_light];
                passes::shadow_volume::record(
                    cmd,
                    &records,
                    fixed,
                    &Volumes {
                        light,
                        gpu_light: packet.gpu_light[light.scene_light],
                        vertices: &r.volumes.expect("volume buffers").vertices,
                        indices: r.volume_indices,
                    },
                    *view,
                    packet.views[*view as usize].front_face,
                    hdr_of(*view),
                    &t.depth,
                    *clear_first,
                    *scissor,
                );
            }
            Step::StencilPlanar {
                planar_light,
                view,
                clear_first,
            } => {
                let light = &packet.planar_lights[*planar_light];
                passes::planar_shadow::record(
                    cmd,
                    &records,
                    fixed,
                    &passes::planar_shadow::Planar {
                        light,
                        gpu_light: packet.gpu_light[light.scene_light],
                        draws: packet.draws_of(*view),
                        casters: &packet.draws,
                        ordinal: packet.scene_view_ordinal(*view),
                        geometry,
                        shadow: r.pipelines.planar_shadow(packet, output),
                    },
                    *view,
                    packet.views[*view as usize].front_face,
                    hdr_of(*view),
                    &t.depth,
                    *clear_first,
                );
            }
            Step::DarkenPlanar { view, .. } => passes::planar_shadow::darken(
                cmd,
                &records,
                &fixed.planar_darken,
                hdr_of(*view),
                &t.depth,
            ),
            Step::MarkMirror { mirror } => passes::mirror::mark(
                cmd,
                &records,
                mirror_pipelines.expect("mirror pipelines"),
                &packet.mirrors[*mirror].draw,
                geometry,
                &t.hdr,
                &t.depth,
            ),
            Step::CompositeMirror { mirror } => passes::mirror::composite(
                cmd,
                &records,
                mirror_pipelines.expect("mirror pipelines"),
                &packet.mirrors[*mirror].draw,
                geometry,
                packet.has_transparency(),
                t.reflection.as_ref().expect("a reflection target"),
                &t.hdr,
                &t.depth,
            ),
            Step::Lighting {
                view,
                lights,
                surfaces,
                stencilled,
                scissor,
                ..
            } => {
                let target = lighting::Target {
                    hdr: hdr_of(*view),
                    depth: &t.depth,
                    atlas: r.atlas,
                    scissor: *scissor,
                };
                let front = packet.views[*view as usize].front_face;
                match surfaces {
                    Surfaces::Forward => lighting::record(
                        cmd,
                        &records,
                        lighting::Surfaces::Forward {
                            draws: packet.draws_of(*view),
                            pipeline_of: &per_group(
                                LitPass::Forward {
                                    samples,
                                    stencilled: *stencilled,
                                    in_mirror: in_mirror(*view),
                                },
                                Some(*lights),
                            ),
                            geometry,
                        },
                        lights,
                        *view,
                        front,
                        &target,
                    ),
                    Surfaces::Deferred => {
                        let pipeline = r.pipelines.lit(
                            LitPass::Deferred {
                                stencilled: *stencilled,
                                in_mirror: in_mirror(*view),
                            },
                            Variant::new(Some(lights), groups, output),
                        );
                        lighting::record(
                            cmd,
                            &records,
                            lighting::Surfaces::Deferred {
                                gbuffer: t.gbuffer.as_ref().expect("a G-buffer"),
                                pipeline,
                            },
                            lights,
                            *view,
                            front,
                            &target,
                        )
                    }
                }
            }
            Step::Transparency {
                view,
                lights,
                peel_layers,
            } => {
                let pass = |t: &TransparentDraw, peeled| LitPass::Transparent {
                    samples,
                    in_mirror: in_mirror(*view),
                    equation: t.blend.equation,
                    peeled,
                };
                let pipeline_of = |t: &TransparentDraw, peeled| {
                    let group = std::slice::from_ref(&t.draw.group);
                    pipelines.lit(
                        pass(t, peeled),
                        Variant::new(lights.as_ref(), group, output),
                    )
                };
                let transparent = passes::transparency::Transparent {
                    draws: packet.transparent_of(*view),
                    pipeline_of: &pipeline_of,
                    geometry,
                    sorted_indices: r.sorted_indices,
                    lights: *lights,
                    view: *view,
                    view_front: packet.views[*view as usize].front_face,
                };
                let target = passes::transparency::Target {
                    hdr: hdr_of(*view),
                    depth: &t.depth,
                    atlas: r.atlas,
                };
                match peel_layers {
                    0 => passes::transparency::record(cmd, &records, &transparent, &target),
                    &layers => passes::peel::record(
                        cmd,
                        &records,
                        &transparent,
                        &target,
                        r.pipelines.peel(in_mirror(*view), output),
                        t.peel.as_ref().expect("a peel layer"),
                        layers,
                    ),
                }
            }
            Step::Encode { lights } => {
                // Only a fused step (the plan's deferred frames without mirrors or darkening)
                // reads the G-buffer: the encode alone reads the HDR target.
                let deferred = lights.as_ref().map(|set| DeferredLights {
                    lights: set,
                    gbuffer: t.gbuffer.as_ref().expect("a G-buffer"),
                    depth: &t.depth,
                    atlas: r.atlas,
                    background_code: r.background_code,
                });
                let pipeline = match deferred {
                    Some(_) => r.pipelines.lit(
                        LitPass::DeferredEncode,
                        Variant::new(lights.as_ref(), groups, output),
                    ),
                    None => &fixed.encode,
                };
                passes::encode::record(
                    cmd,
                    &records,
                    pipeline,
                    &t.hdr,
                    &t.encoded,
                    crate::plan::CAMERA_VIEW,
                    deferred,
                );
            }
            Step::ReadStencil => passes::readback::stencil(
                cmd,
                &t.depth,
                r.stencil_readback.expect("a stencil readback buffer"),
            ),
            // A frame nobody reads back (a viewer's) skips the copy.
            Step::Readback => {
                if let Some(buffer) = r.readback {
                    passes::readback::encoded(cmd, &t.encoded, buffer)
                }
            }
        }
        timestamps.mark(cmd, StepName(step, packet).to_string());
    }
}
