//! The frame plan: the ordered steps of one frame, decided from the packet alone. The
//! planner drops what a frame does not need: with no stencilled light, ambient, emissive and
//! every light are one pass that also encodes (at 1 sample); with stencilled lights the
//! depth step writes a G-buffer once and each light's lighting step reads it instead of
//! rasterising the scene again (at 1 sample; 4 samples keep forward lighting, which shades
//! each pixel once per primitive covering it and lets the stencil decide per sample).

use super::draw::CAMERA_VIEW;
use super::lights::LightSet;
use super::packet::FramePacket;
use super::request::Request;
use super::targets::TargetSize;
use crate::codes::DebugView;

mod names;
mod passes;
mod stencil_counts;
pub use names::{StepKind, StepName};

/// Where a lighting step finds the surfaces it lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Surfaces {
    /// The scene drawn again with depth EQUAL: the visible surface of each sample.
    Forward,
    /// The G-buffer the depth step wrote: one full-screen pass, no geometry.
    Deferred,
}

/// Shadows on glass (T4 with stencilled lights): the transparent surfaces a step works on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransparentPart {
    /// `exact`: layer `L` peeled (0 the farthest), its depth the scene's.
    Layer(u32),
    /// `exact`: whatever lies nearer than the last layer peeled, in the packet's order; it
    /// takes the last layer's counts.
    Nearer,
    /// `sorted`: `FramePacket::transparent_of(view)[i]`, one object, whose nearest surface
    /// the counts of all its surfaces are taken at (a two-sided bubble's back as its front).
    Object(usize),
}

impl TransparentPart {
    /// Whether it is a peeled layer's (`exact`).
    pub fn peeled(self) -> bool {
        !matches!(self, TransparentPart::Object(_))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// D2: the casters' depth into one atlas layer (`FramePacket::layer_jobs[job]`).
    ShadowMap { job: usize },
    /// Depth of the opaque scene seen from `view`, emissive + ambient (L3) into the HDR
    /// target, and with `gbuffer` the surfaces (position, normal, object, primitive) that
    /// deferred lighting steps read. Clears depth and stencil; a mirror's reflected view
    /// instead draws over the marked pixels alone, into the reflection target.
    DepthAmbient { view: u32, gbuffer: bool },
    /// `background = "environment"`: what `view`'s rays see of the environment written
    /// into its HDR (or reflection) target wherever its depth step left the far plane,
    /// before any transparent surface is composited over it.
    Background { view: u32 },
    /// 1 sample and no stencilled light: depth, emissive + ambient and `lights`, encoded to
    /// 8-bit codes in the same pass (no HDR target, no separate encode).
    ForwardEncoded { view: u32, lights: Option<LightSet> },
    /// D3: one light's shadow volumes into the stencil's count bits
    /// (`FramePacket::volume_lights[volume_light]`); `clear_first` zeroes the counts first.
    StencilVolumes {
        volume_light: usize,
        view: u32,
        clear_first: bool,
        /// The light's screen bounds in this view, when it has a range.
        scissor: Option<[u32; 4]>,
    },
    /// D1: one planar light's shadows on its receivers into the stencil's count bits
    /// (`FramePacket::planar_lights[planar_light]`): per receiver, its visible pixels
    /// marked with the planar bit, the casters flattened onto its plane counted once where
    /// the bit is set, the bit cleared again. `clear_first` zeroes the counts first.
    StencilPlanar {
        planar_light: usize,
        view: u32,
        clear_first: bool,
    },
    /// D1 `darken`, after every lighting step of `view`: its HDR target multiplied by
    /// `FramePacket::planar_darken` where the count bits are not 0, i.e. where the
    /// `StencilPlanar` step just before it counted this planar light's shadow.
    DarkenPlanar { planar_light: usize, view: u32 },
    /// L1: `FramePacket::mirrors[mirror]` drawn with depth EQUAL from the camera sets the
    /// mirror bit on its visible pixels, whose depth is then reset to the far plane: the
    /// reflected view's steps that follow draw there alone.
    MarkMirror { mirror: usize },
    /// L1: the reflection target times the mirror's ks added to the HDR target where the
    /// mirror bit is set, which is then cleared.
    CompositeMirror { mirror: usize },
    /// Adds `lights` into the view's HDR target; `stencilled`: only where the count bits
    /// are 0.
    Lighting {
        view: u32,
        lights: LightSet,
        surfaces: Surfaces,
        stencilled: bool,
        /// The light's screen bounds, when it has a range.
        scissor: Option<[u32; 4]>,
        /// The scene light a stencilled step belongs to (for its name).
        scene_light: Option<usize>,
    },
    /// T2-T4: `view`'s transparent draws (`FramePacket::transparent_of`), each lit by
    /// `lights` and blended over what its view's HDR target holds, depth-tested against the
    /// opaque scene without writing depth. `peel_layers` 0: in the packet's far-to-near
    /// order; otherwise (`exact`) that many layers peeled per pixel, farthest first, and
    /// whatever lies nearer still in that order.
    Transparency {
        view: u32,
        lights: Option<LightSet>,
        peel_layers: u32,
        /// With stencilled lights, the part of them this step shades (its lights' counts
        /// in the glass-lit mask); `None`: all of them, in one step.
        part: Option<TransparentPart>,
    },
    /// T4 `exact`, before `view`'s first layer: its transparent fragments in front of the
    /// opaque scene counted per pixel and copied to the host, where the frame stops until
    /// they are read: the plan made again from what they say (`FramePacket::peel_counts`)
    /// peels as many layers as the view has, each in the bounds of the pixels that have it
    /// (`plan/peel.rs`). Until then the plan holds every layer to the cap.
    CountLayers { view: u32 },
    /// Shadows on glass: the depth stencilled lights count against for `part`: a peeled
    /// layer's (T4 `exact` steps 1 and 2, into the scene's depth), or one transparent
    /// object's nearest surface (into the glass depth, cleared).
    TransparentDepth { view: u32, part: TransparentPart },
    /// Shadows on glass: one stencilled light's volumes (D3) or planar shadows (D1)
    /// counted against `part`'s depth, and where its count is 0 the light's layer of the
    /// glass-lit mask set to 1 (0 elsewhere). `clear_first` zeroes the counts first.
    GlassShadows {
        view: u32,
        light: Stencilled,
        part: TransparentPart,
        clear_first: bool,
    },
    /// The HDR target (resolved from its samples) tone-mapped and encoded into 8-bit codes;
    /// with `lights`, those lights are first added from the G-buffer (a fused step).
    Encode { lights: Option<LightSet> },
    /// The debug light's stencil counts copied to the host.
    ReadStencil,
    /// The HDR target (its samples averaged first at 4 samples) copied to the host: the
    /// linear image before tone mapping (`--out FILE.pfm`).
    ReadLinear,
    /// The encoded image copied to the host.
    Readback,
}

impl Step {
    /// The scene view a step draws from (shadow-map layers have their own; encode and the
    /// copies draw none).
    pub fn view(&self) -> Option<u32> {
        match *self {
            Step::DepthAmbient { view, .. }
            | Step::Background { view }
            | Step::ForwardEncoded { view, .. }
            | Step::StencilVolumes { view, .. }
            | Step::StencilPlanar { view, .. }
            | Step::DarkenPlanar { view, .. }
            | Step::Transparency { view, .. }
            | Step::TransparentDepth { view, .. }
            | Step::CountLayers { view }
            | Step::GlassShadows { view, .. }
            | Step::Lighting { view, .. } => Some(view),
            _ => None,
        }
    }
}

/// A light whose shadows a stencil step of its own resolves: an index into
/// `FramePacket::volume_lights` (D3) or `planar_lights` (D1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stencilled {
    Volume(usize),
    Planar(usize),
}

impl Stencilled {
    pub fn scene_light(self, packet: &FramePacket) -> usize {
        match self {
            Stencilled::Volume(i) => packet.volume_lights[i].scene_light,
            Stencilled::Planar(i) => packet.planar_lights[i].scene_light,
        }
    }

    /// Its layer of the glass-lit mask: its place among the stencilled lights, which the
    /// GPU's light list holds after the plain ones (`FramePacket::pack_lights`).
    pub fn glass_layer(self, packet: &FramePacket) -> u32 {
        packet.gpu_light[self.scene_light(packet)] - packet.plain_lights
    }
}

/// What every scene view (the camera's, each mirror's) draws after its depth step: the
/// same lights, shadows and darkening, so a reflection is lit like the world it shows.
struct ViewLights<'a> {
    /// The plain lights in one step, unless the encode step adds them.
    plain: Option<LightSet>,
    stencilled: &'a [Stencilled],
    darkened: &'a [usize],
    surfaces: Surfaces,
    gbuffer: bool,
    stencil_view: bool,
}

impl ViewLights<'_> {
    /// The steps of one scene view from its depth step to its last darken step.
    fn push_steps(&self, packet: &FramePacket, view: u32, steps: &mut Vec<Step>) {
        let surfaces = self.surfaces;
        // A reflected view starts from the stencil counts the camera's view left.
        let in_mirror = packet.views[view as usize].in_mirror;
        steps.push(Step::DepthAmbient {
            view,
            gbuffer: self.gbuffer,
        });
        // No later step of the view writes where its depth is the far plane's: the mirror
        // marks come after, and the lighting steps test depth against the surfaces.
        if packet.output().background_environment {
            steps.push(Step::Background { view });
        }
        if let Some(set) = self.plain {
            steps.push(Step::Lighting {
                view,
                lights: set,
                surfaces,
                stencilled: false,
                scissor: None,
                scene_light: None,
            });
        }
        for &i in self.darkened {
            let scene_light = packet.planar_lights[i].scene_light;
            steps.push(Step::Lighting {
                view,
                lights: LightSet::of(packet, packet.gpu_light[scene_light], 1),
                surfaces,
                stencilled: false,
                scissor: None,
                scene_light: Some(scene_light),
            });
        }
        for (n, &light) in self.stencilled.iter().enumerate() {
            let clear_first = n > 0 || in_mirror;
            let scene_light = light.scene_light(packet);
            // A range's screen bounds are the camera's: a reflection is not scissored.
            let scissor = match light {
                Stencilled::Volume(i) => {
                    let scissor = packet.volume_lights[i].scissor.filter(|_| !in_mirror);
                    steps.push(Step::StencilVolumes {
                        volume_light: i,
                        view,
                        clear_first,
                        scissor,
                    });
                    scissor
                }
                Stencilled::Planar(i) => {
                    steps.push(Step::StencilPlanar {
                        planar_light: i,
                        view,
                        clear_first,
                    });
                    None
                }
            };
            if !self.stencil_view {
                steps.push(Step::Lighting {
                    view,
                    lights: LightSet::of(packet, packet.gpu_light[scene_light], 1),
                    surfaces,
                    stencilled: true,
                    scissor,
                    scene_light: Some(scene_light),
                });
            }
        }
        if self.stencil_view {
            return;
        }
        // Every light is in the view's HDR target now: a planar light's shadow multiplies
        // it by planar_darken, once per light (planar_darken^k), each light's own marking
        // redone over the depth and its counts zeroed first (the previous stencil step's
        // counts are spent). Multiplication does not commute with the later additions, so
        // no darken step may precede a lighting step.
        for (n, &i) in self.darkened.iter().enumerate() {
            steps.push(Step::StencilPlanar {
                planar_light: i,
                view,
                clear_first: n > 0 || !self.stencilled.is_empty() || in_mirror,
            });
            steps.push(Step::DarkenPlanar {
                planar_light: i,
                view,
            });
        }
    }
}

/// T2-T4: `view`'s transparent surfaces over its lit opaque scene, in one step; with
/// stencilled lights, part by part (a peeled layer, or an object), each part's depth first
/// and every stencilled light counted against it, so that glass is shadowed by them too:
/// exactly per layer in `exact` order, at each object's nearest surface in `sorted` order.
fn transparency_steps(
    packet: &FramePacket,
    view: u32,
    lights: Option<LightSet>,
    steps: &mut Vec<Step>,
) {
    let objects = packet.transparent_of(view).len();
    if objects == 0 {
        return;
    }
    // T4 `exact`: the layers counted first; as many peeled as the view has once the
    // counts are read (every layer to the cap before), none when no fragment is in front.
    let (peel_layers, nearer) = packet.peeling(view);
    if packet.peel_layers > 0 {
        steps.push(Step::CountLayers { view });
        if peel_layers == 0 && !nearer {
            return;
        }
    }
    let shade = |part| Step::Transparency {
        view,
        lights,
        peel_layers,
        part,
    };
    // Every stencilled light, darkened planar ones too: the mask says which lights reach a
    // surface, whatever they then do there.
    let stencilled: Vec<Stencilled> = (0..packet.volume_lights.len())
        .map(Stencilled::Volume)
        .chain((0..packet.planar_lights.len()).map(Stencilled::Planar))
        .collect();
    if stencilled.is_empty() {
        steps.push(shade(None));
        return;
    }
    let parts: Vec<TransparentPart> = match packet.peel_layers {
        0 => (0..objects).map(TransparentPart::Object).collect(),
        _ => (0..peel_layers).map(TransparentPart::Layer).collect(),
    };
    for part in parts {
        steps.push(Step::TransparentDepth { view, part });
        for (n, &light) in stencilled.iter().enumerate() {
            steps.push(Step::GlassShadows {
                view,
                light,
                part,
                // The glass depth starts cleared; the scene's holds the last step's counts.
                clear_first: n > 0 || matches!(part, TransparentPart::Layer(_)),
            });
        }
        steps.push(shade(Some(part)));
    }
    if packet.peel_layers > 0 && nearer {
        steps.push(shade(Some(TransparentPart::Nearer)));
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct FramePlan {
    pub steps: Vec<Step>,
}

impl FramePlan {
    pub fn new(packet: &FramePacket, options: &Request) -> FramePlan {
        let samples = packet.output().samples;
        let debug_gpu_light = packet.gpu_light.get(options.debug_light).copied();
        // Which lights this frame evaluates: all, or the one a debug view shows.
        let shows = |gpu_light: u32| match options.debug {
            None => true,
            Some(DebugView::Normals | DebugView::Environment) => false,
            Some(DebugView::ShadowMask | DebugView::Cascades | DebugView::Stencil) => {
                Some(gpu_light) == debug_gpu_light
            }
        };
        let plain = match options.debug {
            None if packet.plain_lights > 0 => Some(LightSet::of(packet, 0, packet.plain_lights)),
            Some(DebugView::ShadowMask | DebugView::Cascades) => debug_gpu_light
                .filter(|&l| l < packet.plain_lights)
                .map(|l| LightSet::of(packet, l, 1)),
            _ => None,
        };
        // D1 darken: the planar lights light every pixel (no stencilled lighting step) and
        // darken their shadows once every light is in the HDR target (`DarkenPlanar`).
        let darkened: Vec<usize> = match packet.planar_darken {
            Some(_) => (0..packet.planar_lights.len()).collect(),
            None => vec![],
        };
        // The stencilled lights this frame shows: volume lights, then planar ones (each adds
        // its own light, so the order changes no pixel).
        let stencilled: Vec<Stencilled> = (0..packet.volume_lights.len())
            .map(Stencilled::Volume)
            .chain(
                (0..packet.planar_lights.len())
                    .filter(|_| darkened.is_empty())
                    .map(Stencilled::Planar),
            )
            .filter(|s| shows(packet.gpu_light[s.scene_light(packet)]))
            .collect();
        let stencil_view = options.debug == Some(DebugView::Stencil);

        let mut steps = vec![];
        let mirrors = !packet.mirrors.is_empty();
        let transparent = packet.has_transparency();
        // T2-T4 need the opaque scene's value in the HDR target to composite over.
        // A linear frame reads the HDR target back: every light must be in it.
        // The environment behind the scene is shaded into the HDR target too.
        let background = packet.output().background_environment;
        let one_pass = !(stencil_view || mirrors || transparent || options.linear || background);
        if samples == 1 && stencilled.is_empty() && darkened.is_empty() && one_pass {
            steps.push(Step::ForwardEncoded {
                view: CAMERA_VIEW,
                lights: plain,
            });
        } else {
            let deferred = samples == 1 && packet.rasterising_costs_more_than_a_gbuffer();
            // A deferred frame adds its plain lights in the encode step, unless a darken step
            // must multiply them first (the product is of the whole lit value) or a mirror's
            // reflection overwrites the G-buffer where it shows.
            // Nor may transparency composite before the plain lights are added.
            // Nor may the background's pixels keep the cleared code.
            let fuse = deferred
                && darkened.is_empty()
                && !mirrors
                && !transparent
                && !options.linear
                && !background;
            let lights = ViewLights {
                plain: plain.filter(|_| !fuse),
                stencilled: &stencilled,
                darkened: &darkened,
                surfaces: if deferred {
                    Surfaces::Deferred
                } else {
                    Surfaces::Forward
                },
                gbuffer: deferred && !stencil_view,
                stencil_view,
            };
            lights.push_steps(packet, CAMERA_VIEW, &mut steps);
            if stencil_view {
                steps.push(Step::ReadStencil);
                return FramePlan::with_shadow_maps(packet, steps);
            }
            // L1, one mirror at a time, once the camera's view is lit: its visible pixels
            // marked and their depth reset, the scene drawn and lit again from the
            // reflected view there (into the reflection target), then added to the pixels.
            // T4: each view's transparent surfaces over its lit opaque scene, the camera's
            // last, over its mirrors' reflections too.
            let all_lights = (!packet.lights.is_empty())
                .then(|| LightSet::of(packet, 0, packet.lights.len() as u32));
            for (mirror, m) in packet.mirrors.iter().enumerate() {
                steps.push(Step::MarkMirror { mirror });
                lights.push_steps(packet, m.view, &mut steps);
                transparency_steps(packet, m.view, all_lights, &mut steps);
                steps.push(Step::CompositeMirror { mirror });
            }
            transparency_steps(packet, CAMERA_VIEW, all_lights, &mut steps);
            if options.linear {
                steps.push(Step::ReadLinear);
                return FramePlan::with_shadow_maps(packet, steps);
            }
            steps.push(Step::Encode {
                lights: plain.filter(|_| fuse),
            });
        }
        steps.push(Step::Readback);
        FramePlan::with_shadow_maps(packet, steps)
    }

    /// Prepends the shadow-map layers of every light a lighting step evaluates.
    fn with_shadow_maps(packet: &FramePacket, steps: Vec<Step>) -> FramePlan {
        let lit = |gpu_light: u32| -> bool {
            steps.iter().any(|s| match s {
                Step::ForwardEncoded {
                    lights: Some(set), ..
                }
                | Step::Lighting { lights: set, .. }
                | Step::Transparency {
                    lights: Some(set), ..
                }
                | Step::Encode { lights: Some(set) } => {
                    (set.first..set.first + set.count).contains(&gpu_light)
                }
                _ => false,
            })
        };
        let mut all: Vec<Step> = packet
            .layer_jobs
            .iter()
            .enumerate()
            .filter(|(_, j)| lit(packet.gpu_light[j.scene_light]))
            .map(|(job, _)| Step::ShadowMap { job })
            .collect();
        all.extend(steps);
        FramePlan { steps: all }
    }

    /// The targets this plan renders into.
    pub fn target_size(&self, packet: &FramePacket) -> TargetSize {
        let output = packet.output();
        TargetSize {
            width: output.width,
            height: output.height,
            samples: output.samples,
            stencil: self.needs_stencil(),
            gbuffer: self.needs_gbuffer(),
            reflection: self.needs_reflection(),
            peel: self.needs_peel_layer(),
            linear: output.samples > 1 && self.steps.contains(&Step::ReadLinear),
            glass_layers: match self
                .steps
                .iter()
                .any(|s| matches!(s, Step::GlassShadows { .. }))
            {
                true => packet.lights.len() as u32 - packet.plain_lights,
                false => 0,
            },
            glass_depth: self.steps.iter().any(|s| {
                matches!(
                    s,
                    Step::TransparentDepth {
                        part: TransparentPart::Object(_),
                        ..
                    }
                )
            }),
        }
    }

    /// Whether the scene depth needs a stencil: every frame but the one-pass one.
    pub fn needs_stencil(&self) -> bool {
        !self
            .steps
            .iter()
            .any(|s| matches!(s, Step::ForwardEncoded { .. }))
    }

    /// Whether a mirror's reflection is drawn (the targets must have a reflection target).
    pub fn needs_reflection(&self) -> bool {
        self.steps
            .iter()
            .any(|s| matches!(s, Step::MarkMirror { .. }))
    }

    /// Whether transparency is peeled (the targets must have a peel layer and the layer
    /// counts).
    pub fn needs_peel_layer(&self) -> bool {
        self.steps
            .iter()
            .any(|s| matches!(s, Step::CountLayers { .. }))
    }

    /// The first layer-count step at or after step `from`, and its view: where a frame's
    /// recording stops until the counts are read back.
    pub fn next_count(&self, from: usize) -> Option<(usize, u32)> {
        (from..self.steps.len()).find_map(|i| match self.steps[i] {
            Step::CountLayers { view } => Some((i, view)),
            _ => None,
        })
    }

    /// Whether a step reads the G-buffer (the targets must have one).
    pub fn needs_gbuffer(&self) -> bool {
        self.steps
            .iter()
            .any(|s| matches!(s, Step::DepthAmbient { gbuffer: true, .. }))
    }

    /// Each step's kind, in order.
    pub fn kinds(&self, packet: &FramePacket) -> Vec<StepKind> {
        self.steps.iter().map(|s| StepKind::of(s, packet)).collect()
    }

    pub fn names<'a>(&'a self, packet: &'a FramePacket) -> impl Iterator<Item = String> + 'a {
        self.steps
            .iter()
            .map(move |s| StepName(s, packet).to_string())
    }
}
