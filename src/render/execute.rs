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
use crate::plan::{Draw, FramePacket, FramePlan, LightSet, Step, StepName, Surfaces};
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
    };
    let samples = packet.output().samples;
    let output = OutputVariant::of(&packet.output());
    let fixed = r.pipelines.fixed(samples, output);
    let geometry = Geometry {
        vertices: &r.scene.vertices,
        indices: &r.scene.indices,
    };
    let t = r.targets;
    let draws: &[Draw] = &packet.draws;
    let groups = &packet.draw_groups;
    // A forward step draws each object with the variant of its (BRDF, shading) group.
    let pipelines = r.pipelines;
    let per_group = |pass: LitPass, lights: Option<LightSet>| {
        move |d: &Draw| {
            pipelines.lit(
                pass,
                Variant::new(lights.as_ref(), std::slice::from_ref(&d.group), output),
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
                    draws,
                    r.atlas,
                    *job as u32,
                    &packet.layer_jobs[*job],
                    first_layer,
                );
                first_layer = false;
            }
            Step::DepthAmbient { view, gbuffer } => {
                let pipeline_of = |d: &Draw| match (gbuffer, &fixed.gbuffer) {
                    (true, Some([phong, _])) if d.group.shading == Shading::Phong => phong,
                    (true, Some([_, triangles])) => triangles,
                    _ => &fixed.depth_ambient,
                };
                let bg = packet.output().background;
                depth_ambient::record(
                    cmd,
                    &records,
                    &pipeline_of,
                    geometry,
                    draws,
                    *view,
                    packet.views[*view as usize].front_face,
                    &depth_ambient::Outputs {
                        hdr: &t.hdr,
                        depth: &t.depth,
                        gbuffer: t.gbuffer.as_ref().filter(|_| *gbuffer),
                        background: [bg.x, bg.y, bg.z, 1.0],
                    },
                );
            }
            Step::ForwardEncoded { view, lights } => passes::forward_encoded::record(
                cmd,
                &records,
                &per_group(LitPass::ForwardEncoded, *lights),
                geometry,
                draws,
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
                    &t.hdr,
                    &t.depth,
                    *clear_first,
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
                        draws,
                        geometry,
                    },
                    *view,
                    packet.views[*view as usize].front_face,
                    &t.hdr,
                    &t.depth,
                    *clear_first,
                );
            }
            Step::DarkenPlanar { .. } => {
                passes::planar_shadow::darken(cmd, &records, &fixed.planar_darken, &t.hdr, &t.depth)
            }
            Step::Lighting {
                view,
                lights,
                surfaces,
                stencilled,
                scissor,
                ..
            } => {
                let target = lighting::Target {
                    hdr: &t.hdr,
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
                            draws,
                            pipeline_of: &per_group(
                                LitPass::Forward {
                                    samples,
                                    stencilled: *stencilled,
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
            Step::Encode { lights } => {
                let deferred = plan.needs_gbuffer().then(|| DeferredLights {
                    lights: lights.as_ref(),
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
