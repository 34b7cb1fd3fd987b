//! Each step of the plan as the passes it records (`plan/pass.rs`): the one place that says
//! what a step renders into, what it samples, with which preset and through which program.

use super::stencil_counts::{planar_count, volume_count};
use super::{FramePlan, Stencilled, Step, Surfaces, TransparentPart};
use crate::lighting::encode::encode_pixel;
use crate::plan::draw::CAMERA_VIEW;
use crate::plan::gpu_layout::Push;
use crate::plan::lights::LightSet;
use crate::plan::packet::FramePacket;
use crate::plan::pass::{
    derive_accesses, Attachment, DrawCall, DrawList, Geometry, Lights, Load, Pass, Readback, Work,
};
use crate::plan::pipeline_key::Program;
use crate::plan::preset::{Fixed, Preset};
use crate::plan::targets::Target;
use crate::scene::Transparency;

/// The scene's depth (and stencil) cleared: depth 1, count 0.
const DEPTH_CLEARED: Load = Load::DepthStencil {
    depth: 1.0,
    stencil: 0,
};

impl FramePlan {
    /// Every step's works, in order, with what each does to every image it uses.
    pub fn works(&self, packet: &FramePacket) -> Vec<Vec<Work>> {
        let mut works: Vec<Vec<Work>> = self.steps.iter().map(|s| s.works(packet)).collect();
        derive_accesses(works.iter_mut().flatten());
        works
    }
}

/// A draw call.
pub(super) fn call(
    program: Program,
    (preset, in_mirror): (Preset, bool),
    lights: Lights,
    geometry: Geometry,
    view: u32,
    push: Push,
) -> DrawCall {
    DrawCall {
        program,
        fixed: Fixed::new(preset, in_mirror),
        lights,
        geometry,
        view,
        push,
    }
}

/// A full-screen draw call of a program that evaluates no light.
fn full_screen(program: Program, preset: (Preset, bool), record: u32, view: u32) -> DrawCall {
    call(
        program,
        preset,
        Lights::Output,
        Geometry::FullScreen { record },
        view,
        Push::default(),
    )
}

/// The push constants of a step that adds `lights`.
fn lights_push(lights: Option<&LightSet>) -> Push {
    Push {
        first_light: lights.map_or(0, |s| s.first),
        light_count: lights.map_or(0, |s| s.count),
        ..Push::default()
    }
}

/// The push constants of a step of one light (GPU index `gpu_light`).
pub(super) fn one_light(gpu_light: u32) -> Push {
    Push {
        first_light: gpu_light,
        light_count: 1,
        ..Push::default()
    }
}

/// Over the scene's depth and stencil as the steps before left them.
fn over_depth(colors: Vec<Attachment>, draws: Vec<DrawCall>) -> Pass {
    Pass::new(
        colors,
        Some(Attachment::new(Target::Depth, Load::Keep)),
        draws,
    )
}

/// Zeroes the count bits, keeping the planar and mirror bits (a clear of the attachment
/// would take them too).
pub(super) fn clear_counts(view: u32) -> DrawCall {
    full_screen(
        Program::FullScreenDepthStencil,
        (Preset::StencilClearCounts, false),
        0,
        view,
    )
}

/// T4 `exact` steps 1 and 2: the next layer's (farthest) depth into the peel layer, then
/// that depth as the scene's, inside `scissor` (the pixels that have the layer, once the
/// view's layers are counted: elsewhere the depth stays the last layer's, past which
/// nothing is left).
fn peel(view: u32, in_mirror: bool, scissor: Option<[u32; 4]>) -> Vec<Work> {
    let depth = call(
        Program::PeelDepth,
        (Preset::PeelDepth, in_mirror),
        Lights::Output,
        Geometry::Transparent { only: None },
        view,
        Push::default(),
    );
    let layer = Attachment::new(Target::Peel, Load::Color([0.0; 4]));
    let store = full_screen(Program::PeelStore, (Preset::PeelStore, in_mirror), 0, view);
    vec![
        Work::Render(Pass {
            scissor,
            ..over_depth(vec![layer], vec![depth])
        }),
        Work::Render(Pass {
            scissor,
            ..over_depth(vec![], vec![store]).reading(&[Target::Peel])
        }),
    ]
}

/// T4 `exact`, before the first layer: the view's transparent fragments in front of the
/// opaque scene counted per pixel, and the counts copied to the host.
fn count_layers(view: u32, in_mirror: bool) -> Vec<Work> {
    let count = call(
        Program::LayerCount,
        (Preset::LayerCount, in_mirror),
        Lights::Output,
        Geometry::Transparent { only: None },
        view,
        Push::default(),
    );
    let counts = Attachment::new(Target::LayerCount, Load::Color([0.0; 4]));
    vec![
        Work::Render(over_depth(vec![counts], vec![count])),
        Work::Copy {
            from: Target::LayerCount,
            to: Readback::LayerCounts,
            accesses: vec![],
        },
    ]
}

impl Step {
    /// What the step records: its passes (and copies), in order.
    pub fn works(&self, packet: &FramePacket) -> Vec<Work> {
        let in_mirror = |view: u32| packet.views[view as usize].in_mirror;
        // A reflected view draws into the reflection target, the camera's into the HDR one.
        let hdr_of = |view: u32| match in_mirror(view) {
            true => Target::Reflection,
            false => Target::Hdr,
        };
        let output = packet.output();
        let code = encode_pixel(output.background, output.tonemap, output.encoding);
        let background_code = [code[0] as u32, code[1] as u32, code[2] as u32, 255];
        let pass = |p: Pass| vec![Work::Render(p)];
        match *self {
            Step::ShadowMap { job } => {
                let j = &packet.layer_jobs[job];
                let layer = Attachment {
                    layer: Some(job as u32),
                    ..Attachment::new(Target::Atlas, DEPTH_CLEARED)
                };
                let casters = call(
                    Program::ShadowDepth,
                    (Preset::ShadowDepth, false),
                    Lights::Output,
                    Geometry::Objects(DrawList::Casters { except: None }),
                    j.view,
                    Push::default(),
                );
                pass(Pass {
                    area: Some(j.size),
                    ..Pass::new(vec![], Some(layer), vec![casters])
                })
            }
            Step::DepthAmbient { view, gbuffer } => {
                let bg = output.background;
                let mut colors = vec![Attachment::new(
                    hdr_of(view),
                    Load::Color([bg.x, bg.y, bg.z, 1.0]),
                )];
                if gbuffer {
                    // Background pixels keep zeros and are never read (deferred steps test
                    // depth).
                    for g in [Target::GBufferA, Target::GBufferB] {
                        colors.push(Attachment::new(g, Load::Uint([0; 4])));
                    }
                }
                // A reflected view keeps the depth and stencil the mirror's mark left.
                let depth = match in_mirror(view) {
                    true => Load::Keep,
                    false => DEPTH_CLEARED,
                };
                let program = match gbuffer {
                    true => Program::GBuffer,
                    false => Program::DepthAmbient,
                };
                // The environment light is added with the ambient term, evaluated as each
                // draw's surface model places it (include/environment.glsl): a variant of
                // no lights on the draw's group.
                let lights = match output.environment {
                    true => Lights::EachGroup(None),
                    false => Lights::Output,
                };
                let draw = call(
                    program,
                    (Preset::Opaque, in_mirror(view)),
                    lights,
                    Geometry::Objects(DrawList::View(view)),
                    view,
                    Push::default(),
                );
                let depth = Attachment::new(Target::Depth, depth);
                pass(Pass::new(colors, Some(depth), vec![draw]))
            }
            // Over the view's depth step: where its depth is still the far plane's 1, what
            // the view's rays see of the environment (in a reflected view, the mirror's
            // marked pixels alone).
            Step::Background { view } => {
                let seen = full_screen(
                    Program::Background,
                    (Preset::Background, in_mirror(view)),
                    0,
                    view,
                );
                let hdr = Attachment::new(hdr_of(view), Load::Keep);
                pass(over_depth(vec![hdr], vec![seen]))
            }
            Step::ForwardEncoded { view, lights } => {
                let draw = call(
                    Program::ForwardEncoded,
                    (Preset::Opaque, false),
                    Lights::EachGroup(lights),
                    Geometry::Objects(DrawList::View(view)),
                    view,
                    lights_push(lights.as_ref()),
                );
                // Cleared to the background's code: pixels no surface covers need no shading.
                let encoded = Attachment::new(Target::Encoded, Load::Uint(background_code));
                let depth = Attachment::new(Target::Depth, DEPTH_CLEARED).discard_after();
                pass(Pass::new(vec![encoded], Some(depth), vec![draw]).reading(&[Target::Atlas]))
            }
            Step::StencilVolumes {
                volume_light,
                view,
                clear_first,
                scissor,
            } => pass(volume_count(
                packet,
                (volume_light, view, clear_first),
                scissor,
                Target::Depth,
            )),
            Step::StencilPlanar {
                planar_light,
                view,
                clear_first,
            } => {
                // Each receiver with the draw its depth step drew it with.
                let draws = packet.draws_of(view);
                let receiver = |object| draws.iter().find(|d| d.object == object).copied();
                pass(planar_count(
                    packet,
                    (planar_light, view, clear_first),
                    &receiver,
                    Target::Depth,
                ))
            }
            // In a reflected view the whole reflection target is darkened where counted:
            // only the mirror's pixels are composited.
            Step::DarkenPlanar { view, .. } => {
                let darken = full_screen(
                    Program::Darken,
                    (Preset::DarkenPlanarShadows, false),
                    0,
                    CAMERA_VIEW,
                );
                let hdr = Attachment::new(hdr_of(view), Load::Keep);
                pass(over_depth(vec![hdr], vec![darken]))
            }
            Step::MarkMirror { mirror } => {
                let draw = packet.mirrors[mirror].draw;
                let mark = call(
                    Program::SurfaceDepthStencil,
                    (Preset::MarkMirror, false),
                    Lights::Output,
                    Geometry::Objects(DrawList::One(draw)),
                    CAMERA_VIEW,
                    Push::default(),
                );
                let reset = full_screen(
                    Program::FullScreenDepthStencil,
                    (Preset::ResetDepthInMirror, false),
                    0,
                    CAMERA_VIEW,
                );
                pass(over_depth(vec![], vec![mark, reset]))
            }
            Step::CompositeMirror { mirror } => {
                let draw = packet.mirrors[mirror].draw;
                let mut works = vec![];
                // The camera's transparent surfaces come later (T4): the mirror's own depth
                // back where it is marked, for them to be tested against.
                if packet.has_transparency() {
                    let restore = call(
                        Program::SurfaceDepthStencil,
                        (Preset::RestoreDepthInMirror, false),
                        Lights::Output,
                        Geometry::Objects(DrawList::One(draw)),
                        CAMERA_VIEW,
                        Push::default(),
                    );
                    works.push(Work::Render(over_depth(vec![], vec![restore])));
                }
                // ks, the mirror's material, through its draw record.
                let composite = full_screen(
                    Program::CompositeMirror,
                    (Preset::CompositeMirror, false),
                    draw.object,
                    CAMERA_VIEW,
                );
                let hdr = Attachment::new(Target::Hdr, Load::Keep);
                let p = over_depth(vec![hdr], vec![composite]).reading(&[Target::Reflection]);
                works.push(Work::Render(p));
                works
            }
            Step::Lighting {
                view,
                lights,
                surfaces,
                stencilled,
                scissor,
                ..
            } => {
                let m = in_mirror(view);
                let (draw, reads): (DrawCall, &[Target]) = match surfaces {
                    Surfaces::Forward => (
                        call(
                            Program::ForwardLighting,
                            match stencilled {
                                true => (Preset::AdditiveLightStencilled, m),
                                false => (Preset::AdditiveLight, m),
                            },
                            Lights::EachGroup(Some(lights)),
                            Geometry::Objects(DrawList::View(view)),
                            view,
                            lights_push(Some(&lights)),
                        ),
                        &[Target::Atlas],
                    ),
                    Surfaces::Deferred => (
                        call(
                            Program::DeferredLighting,
                            match stencilled {
                                true => (Preset::LightOverSurfacesStencilled, m),
                                false => (Preset::LightOverSurfaces, m),
                            },
                            Lights::AllGroups(lights),
                            Geometry::FullScreen { record: 0 },
                            view,
                            lights_push(Some(&lights)),
                        ),
                        &[Target::GBufferA, Target::GBufferB, Target::Atlas],
                    ),
                };
                let hdr = Attachment::new(hdr_of(view), Load::Keep);
                pass(Pass {
                    scissor,
                    ..over_depth(vec![hdr], vec![draw]).reading(reads)
                })
            }
            Step::Transparency {
                view,
                lights,
                peel_layers,
                part,
            } => {
                let m = in_mirror(view);
                let push = lights_push(lights.as_ref());
                // Once the view's layers are counted, each layer draws where it is, and
                // what lies nearer than the last where there is more.
                let counts = packet.peel_counts(view);
                let layer_bounds = |layer: u32| counts.and_then(|c| c.layer(layer));
                let nearer_bounds = counts.and_then(|c| c.nearer);
                // Lit and blended over the view's target, each draw with its own equation;
                // with stencilled lights, their counts read from the glass-lit mask.
                let blend = |peeled, only, scissor| {
                    let draw = call(
                        Program::Transparent,
                        (
                            Preset::Transparent {
                                equation: Transparency::Interpolated,
                                peeled,
                                per_pixel: false,
                            },
                            m,
                        ),
                        Lights::EachGroup(lights),
                        Geometry::Transparent { only },
                        view,
                        push,
                    );
                    let hdr = Attachment::new(hdr_of(view), Load::Keep);
                    // The mask is read by every transparent draw (a stand-in without
                    // stencilled lights), so it is declared: its layout follows.
                    let reads = [Target::Atlas, Target::GlassLit];
                    Work::Render(Pass {
                        scissor,
                        ..over_depth(vec![hdr], vec![draw]).reading(&reads)
                    })
                };
                match part {
                    None => {
                        let mut works = vec![];
                        for layer in 0..peel_layers {
                            // 1. and 2. the layer's depth as the scene's; 3. the layer's
                            // fragments, lit and blended.
                            let scissor = layer_bounds(layer);
                            works.extend(peel(view, m, scissor));
                            works.push(blend(true, None, scissor));
                        }
                        // What lies nearer than the last layer (everything, unpeeled),
                        // sorted, unless the counts found nothing there.
                        if packet.peeling(view).1 {
                            works.push(blend(false, None, nearer_bounds));
                        }
                        works
                    }
                    Some(TransparentPart::Layer(layer)) => {
                        vec![blend(true, None, layer_bounds(layer))]
                    }
                    Some(TransparentPart::Nearer) => vec![blend(false, None, nearer_bounds)],
                    Some(TransparentPart::Object(i)) => vec![blend(false, Some(i), None)],
                }
            }
            Step::CountLayers { view } => count_layers(view, in_mirror(view)),
            Step::TransparentDepth { view, part } => match part {
                TransparentPart::Layer(layer) => {
                    let scissor = packet.peel_counts(view).and_then(|c| c.layer(layer));
                    peel(view, in_mirror(view), scissor)
                }
                TransparentPart::Nearer => peel(view, in_mirror(view), None),
                TransparentPart::Object(i) => {
                    // The object's own triangles in the mesh's order: its nearest depth is
                    // the same in any order.
                    let object = packet.transparent_of(view)[i].draw.object;
                    let nearest = call(
                        Program::SurfaceDepthStencil,
                        (Preset::GlassNearestDepth, false),
                        Lights::Output,
                        Geometry::Objects(DrawList::One(packet.casters[object as usize])),
                        view,
                        Push::default(),
                    );
                    let depth = Attachment::new(Target::GlassDepth, DEPTH_CLEARED);
                    pass(Pass::new(vec![], Some(depth), vec![nearest]))
                }
            },
            Step::GlassShadows {
                view,
                light,
                part,
                clear_first,
            } => {
                let depth = match part {
                    TransparentPart::Object(_) => Target::GlassDepth,
                    TransparentPart::Layer(_) | TransparentPart::Nearer => Target::Depth,
                };
                let count = match light {
                    // A range's screen bounds are the camera's: a reflection is not scissored.
                    Stencilled::Volume(i) => {
                        let scissor = packet.volume_lights[i].scissor.filter(|_| !in_mirror(view));
                        volume_count(packet, (i, view, clear_first), scissor, depth)
                    }
                    Stencilled::Planar(i) => {
                        // The transparent receivers of this part, each drawn as in the mesh.
                        let all = packet.transparent_of(view);
                        let ours: &[_] = match part {
                            TransparentPart::Object(k) => &all[k..=k],
                            TransparentPart::Layer(_) | TransparentPart::Nearer => all,
                        };
                        let receiver = |object: u32| {
                            ours.iter()
                                .any(|t| t.draw.object == object)
                                .then(|| packet.casters[object as usize])
                        };
                        planar_count(packet, (i, view, clear_first), &receiver, depth)
                    }
                };
                let mask = Attachment {
                    layer: Some(light.glass_layer(packet)),
                    ..Attachment::new(Target::GlassLit, Load::Color([0.0; 4]))
                };
                let lit = full_screen(Program::GlassLit, (Preset::GlassLit, false), 0, view);
                let depth = Attachment::new(depth, Load::Keep);
                vec![
                    Work::Render(count),
                    Work::Render(Pass::new(vec![mask], Some(depth), vec![lit])),
                ]
            }
            Step::Encode { lights: None } => {
                let encode =
                    full_screen(Program::Encode, (Preset::FullScreen, false), 0, CAMERA_VIEW);
                // Every pixel is written: nothing to clear.
                let encoded = Attachment::new(Target::Encoded, Load::DontCare);
                pass(Pass::new(vec![encoded], None, vec![encode]).reading(&[Target::Hdr]))
            }
            // The fused step: the plain lights from the G-buffer added to the HDR target's
            // value, only where a surface is; the rest keeps the background's code.
            Step::Encode {
                lights: Some(lights),
            } => {
                let draw = call(
                    Program::DeferredEncode,
                    (Preset::EncodeOverSurfaces, false),
                    Lights::AllGroups(lights),
                    Geometry::FullScreen { record: 0 },
                    CAMERA_VIEW,
                    lights_push(Some(&lights)),
                );
                let encoded = Attachment::new(Target::Encoded, Load::Uint(background_code));
                let depth = Attachment::new(Target::Depth, Load::Keep).discard_after();
                let reads = [
                    Target::Hdr,
                    Target::GBufferA,
                    Target::GBufferB,
                    Target::Atlas,
                ];
                pass(Pass::new(vec![encoded], Some(depth), vec![draw]).reading(&reads))
            }
            Step::ReadStencil => vec![Work::Copy {
                from: Target::Depth,
                to: Readback::Stencil,
                accesses: vec![],
            }],
            Step::Readback => vec![Work::Copy {
                from: Target::Encoded,
                to: Readback::Encoded,
                accesses: vec![],
            }],
            // The HDR target as it is, or at 4 samples their average first (as the encode
            // step averages them) into the 1-sample linear target.
            Step::ReadLinear => {
                let copy = |from| Work::Copy {
                    from,
                    to: Readback::Linear,
                    accesses: vec![],
                };
                match output.samples {
                    1 => vec![copy(Target::Hdr)],
                    _ => {
                        let resolve = full_screen(
                            Program::Resolve,
                            (Preset::FullScreen, false),
                            0,
                            CAMERA_VIEW,
                        );
                        let linear = Attachment::new(Target::Linear, Load::DontCare);
                        let p =
                            Pass::new(vec![linear], None, vec![resolve]).reading(&[Target::Hdr]);
                        vec![Work::Render(p), copy(Target::Linear)]
                    }
                }
            }
        }
    }
}
