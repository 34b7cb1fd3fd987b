//! Passes as data: what each step of the plan renders into, with which fixed-function state
//! and through which pipeline, declared once for every backend. A step is one or more
//! [`Work`]s: a [`Pass`] (one rendering: its colour and depth-stencil attachments by role
//! with their load and store, the images its shaders sample, and its draw calls, each with
//! its pipeline as a [`PipelineKey`]: a [`Program`], a [`Variant`] or the output's constants,
//! and a preset of `preset.rs`), or a copy to the host. The ash backend translates a pass
//! into a dynamic rendering and `vk` values, the wgpu backend into a render pass; both build
//! their pipelines from, and look them up by, the keys made here ([`PassKeys::key`]).
//!
//! Barriers and layouts follow from what the passes declare ([`derive_accesses`]): each pass
//! lists every image it attaches, samples or copies, and whether its contents may be
//! dropped (a clear or an overwrite of an image no earlier pass of the frame wrote), the
//! render-graph idea: no executor tracks an image's last use to decide.

use super::draw::{Draw, DrawGroup};
use super::gpu_layout::Push;
use super::lights::LightSet;
use super::packet::FramePacket;
use super::pipeline_key::{Attachments, PipelineKey, Program, Specialization};
use super::preset::{Fixed, Preset};
use super::targets::{Target, TargetSize};
use super::transparency::{TransparentBlend, TransparentDraw};
use super::variant::{OutputVariant, Variant};
use crate::codes::Shading;

/// How an attachment starts its pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// As the passes before left it.
    Keep,
    /// Every pixel is written: what it held does not matter.
    DontCare,
    /// Cleared to a float colour.
    Color([f32; 4]),
    /// Cleared to an integer colour (the unsigned formats).
    Uint([u32; 4]),
    /// Depth and stencil cleared.
    DepthStencil { depth: f32, stencil: u32 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    pub target: Target,
    /// One layer of an array image (the atlas's).
    pub layer: Option<u32>,
    pub load: Load,
    /// False: the contents are not needed after the pass.
    pub store: bool,
}

impl Attachment {
    pub fn new(target: Target, load: Load) -> Attachment {
        Attachment {
            target,
            layer: None,
            load,
            store: true,
        }
    }

    pub fn discard_after(self) -> Attachment {
        Attachment {
            store: false,
            ..self
        }
    }
}

/// Which lights a draw call's pipelines are specialised to, and over which surfaces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lights {
    /// None: the program evaluates no light (the output's constants).
    Output,
    /// A forward step's: `Variant` of these lights (none: the ambient term alone) on the
    /// surfaces of each draw's group.
    EachGroup(Option<LightSet>),
    /// A full-screen step's: `Variant` of these lights on every surface in view.
    AllGroups(LightSet),
}

/// The draws of one view that a call issues.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DrawList {
    /// What a scene view draws (`FramePacket::draws_of`).
    View(u32),
    /// The opaque draws that cast shadows (D2's casters, and D1's but for one receiver).
    Casters { except: Option<u32> },
    /// One draw (a receiver's or a mirror's).
    One(Draw),
}

impl DrawList {
    /// The draws, in the order they are issued.
    pub fn iter<'a>(&'a self, packet: &'a FramePacket) -> impl Iterator<Item = &'a Draw> + 'a {
        let (all, casters, except): (&[Draw], bool, Option<u32>) = match self {
            DrawList::View(view) => (packet.draws_of(*view), false, None),
            DrawList::Casters { except } => (&packet.draws, true, *except),
            DrawList::One(d) => (std::slice::from_ref(d), false, None),
        };
        all.iter().filter(move |d| {
            (!casters || d.casts_shadows) && except.is_none_or(|object| d.object != object)
        })
    }
}

/// What a draw call draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Geometry {
    /// One full-screen triangle, with the record of object `record` bound (0 where the
    /// shaders read none).
    FullScreen { record: u32 },
    /// Indexed draws of the scene's meshes, one per draw, each with its object's record.
    Objects(DrawList),
    /// D3: one light's volumes (`FramePacket::volume_lights[volume_light]`).
    Volumes { volume_light: usize },
    /// T2-T4: the view's transparent draws, far to near, each with its blend constant and
    /// its triangles (the mesh's or the frame's sorted list's); `only`: the one at that
    /// place in that order.
    Transparent { only: Option<usize> },
}

impl Geometry {
    /// The transparent draws of a `Transparent` call in view `view`, far to near.
    pub fn transparent<'a>(&self, packet: &'a FramePacket, view: u32) -> &'a [TransparentDraw] {
        let all = packet.transparent_of(view);
        match *self {
            Geometry::Transparent { only: Some(i) } => &all[i..=i],
            Geometry::Transparent { only: None } => all,
            _ => &[],
        }
    }
}

/// One draw call of a pass: what it draws, seen from which view, with which push
/// constants, through which pipelines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawCall {
    pub program: Program,
    /// The preset; a transparent draw's equation is its own (`PassKeys::key`).
    pub fixed: Fixed,
    pub lights: Lights,
    pub geometry: Geometry,
    pub view: u32,
    pub push: Push,
}

/// One rendering: its attachments, the images its shaders sample, its draw calls.
#[derive(Clone, Debug, PartialEq)]
pub struct Pass {
    pub colors: Vec<Attachment>,
    pub depth: Option<Attachment>,
    pub reads: Vec<Target>,
    /// The square of this many pixels from the top-left it draws (a shadow-map layer of a
    /// map smaller than the atlas), else the whole of its first attachment.
    pub area: Option<u32>,
    pub scissor: Option<[u32; 4]>,
    pub draws: Vec<DrawCall>,
    /// What the pass does to each image, in order ([`derive_accesses`]).
    pub accesses: Vec<Access>,
}

/// Where a copy to the host lands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Readback {
    /// The encoded image, 4 bytes a pixel.
    Encoded,
    /// The stencil's counts, a byte a pixel (`--debug stencil`).
    Stencil,
    /// The linear image, RGBA in 32-bit floats.
    Linear,
    /// T4 `exact`'s layer counts, a byte a pixel, read before the frame goes on
    /// (`Step::CountLayers`).
    LayerCounts,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Work {
    Render(Pass),
    /// `from` (its stencil for `Readback::Stencil`) copied to the host.
    Copy {
        from: Target,
        to: Readback,
        accesses: Vec<Access>,
    },
}

/// What a pass does with an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Use {
    ColorAttachment,
    /// Depth (and stencil) tested or written.
    DepthAttachment,
    /// Sampled or fetched by fragment shaders.
    Sampled,
    CopySource,
}

/// One image's use by a pass: the barrier before it goes from the image's previous use to
/// `next`; `discard`: what the image held is not needed (the old layout may be dropped).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Access {
    pub target: Target,
    pub next: Use,
    pub discard: bool,
}

impl Pass {
    pub fn new(colors: Vec<Attachment>, depth: Option<Attachment>, draws: Vec<DrawCall>) -> Pass {
        Pass {
            colors,
            depth,
            reads: vec![],
            area: None,
            scissor: None,
            draws,
            accesses: vec![],
        }
    }

    pub fn reading(mut self, reads: &[Target]) -> Pass {
        self.reads.extend_from_slice(reads);
        self
    }

    /// Whether `target` is one of its attachments.
    pub fn attaches(&self, target: Target) -> bool {
        self.colors
            .iter()
            .chain(&self.depth)
            .any(|a| a.target == target)
    }

    pub fn attachments(&self, size: &TargetSize) -> Attachments {
        let mut colors = [None; 3];
        for (slot, a) in colors.iter_mut().zip(&self.colors) {
            *slot = Some(a.target.format(size));
        }
        let first = self.colors.first().or(self.depth.as_ref());
        Attachments {
            colors,
            depth: self.depth.map(|d| d.target.format(size)),
            samples: first.map_or(1, |a| a.target.samples(size)),
        }
    }
}

/// What a pass's draw calls' keys share: the frame's output, samples and surfaces, and
/// the pass's attachments.
pub struct PassKeys<'a> {
    pub output: OutputVariant,
    pub frame_samples: u32,
    pub attachments: Attachments,
    /// Every opaque group in view (`FramePacket::draw_groups`), for `Lights::AllGroups`.
    pub groups: &'a [DrawGroup],
}

impl PassKeys<'_> {
    pub fn of<'a>(pass: &Pass, packet: &'a FramePacket, size: &TargetSize) -> PassKeys<'a> {
        PassKeys {
            output: OutputVariant::of(&packet.output()),
            frame_samples: size.samples,
            attachments: pass.attachments(size),
            groups: &packet.draw_groups,
        }
    }

    /// The pipeline of `call`'s draws of `group` (none: a full-screen or volume call's),
    /// `blend` the transparent draw's own (T2/T3, k_t constant or per pixel).
    pub fn key(
        &self,
        call: &DrawCall,
        group: Option<&DrawGroup>,
        blend: Option<&TransparentBlend>,
    ) -> PipelineKey {
        let specialization = match call.lights {
            Lights::Output => Specialization::Output(self.output),
            Lights::EachGroup(lights) => Specialization::Lit(Variant::new(
                lights.as_ref(),
                group.map(std::slice::from_ref).unwrap_or_default(),
                self.output,
            )),
            Lights::AllGroups(lights) => {
                Specialization::Lit(Variant::new(Some(&lights), self.groups, self.output))
            }
        };
        let fixed = match (call.fixed.preset, blend) {
            (Preset::Transparent { peeled, .. }, Some(b)) => Fixed {
                preset: Preset::Transparent {
                    equation: b.equation,
                    peeled,
                    per_pixel: b.per_pixel,
                },
                ..call.fixed
            },
            _ => call.fixed,
        };
        let masked = group.is_some_and(|g| g.masked) && call.program.maskable();
        // A per-pixel alpha (a cut-off, or T2's k_t) reads the triangle's texture
        // coordinates wherever the program has a build that can.
        let alpha = masked || blend.is_some_and(|b| b.per_pixel);
        let triangles = match alpha {
            true => call.program.has_triangle_build() || call.program == Program::DepthAmbient,
            false => {
                self.has_triangles(call.program)
                    && group.is_some_and(|g| g.shading != Shading::Phong || g.textured)
            }
        };
        PipelineKey {
            program: call.program,
            fixed,
            specialization,
            triangles,
            attachments: self.attachments,
            frame_samples: self.frame_samples,
            masked,
        }
    }

    /// Whether `program` has a build that reads gl_PrimitiveID in this frame: the depth
    /// step's only with an environment, which it evaluates per surface model.
    fn has_triangles(&self, program: Program) -> bool {
        match program {
            Program::DepthAmbient => self.output.environment,
            _ => program.has_triangle_build(),
        }
    }

    /// Every key `call` draws with, once each run of draws that share one (in draw order;
    /// a key may come again).
    pub fn keys<'p>(
        &'p self,
        call: &'p DrawCall,
        packet: &'p FramePacket,
    ) -> Box<dyn Iterator<Item = PipelineKey> + 'p> {
        match &call.geometry {
            Geometry::FullScreen { .. } | Geometry::Volumes { .. } => {
                Box::new(std::iter::once(self.key(call, None, None)))
            }
            Geometry::Objects(list) => {
                let mut last = None;
                Box::new(
                    list.iter(packet)
                        .filter(move |d| last.replace(d.group) != Some(d.group))
                        .map(|d| self.key(call, Some(&d.group), None)),
                )
            }
            Geometry::Transparent { .. } => Box::new(
                call.geometry
                    .transparent(packet, call.view)
                    .iter()
                    .map(|t: &TransparentDraw| self.key(call, Some(&t.draw.group), Some(&t.blend))),
            ),
        }
    }
}

/// Fills every work's `accesses`: for each pass, each image it attaches (colour, depth),
/// samples or copies, in that order. An attachment that is cleared or wholly overwritten
/// discards what the image held, unless it is one layer of an image an earlier work of
/// the frame wrote (the atlas: the other layers hold maps already drawn).
pub fn derive_accesses<'a>(works: impl IntoIterator<Item = &'a mut Work>) {
    let mut written: Vec<Target> = vec![];
    for work in works {
        match work {
            Work::Render(pass) => {
                let mut accesses = vec![];
                let attached = pass
                    .colors
                    .iter()
                    .map(|a| (a, Use::ColorAttachment))
                    .chain(pass.depth.iter().map(|a| (a, Use::DepthAttachment)));
                for (a, next) in attached {
                    let overwritten = a.load != Load::Keep;
                    let whole = a.layer.is_none() || !written.contains(&a.target);
                    accesses.push(Access {
                        target: a.target,
                        next,
                        discard: overwritten && whole,
                    });
                    written.push(a.target);
                }
                accesses.extend(pass.reads.iter().map(|&target| Access {
                    target,
                    next: Use::Sampled,
                    discard: false,
                }));
                pass.accesses = accesses;
            }
            Work::Copy { from, accesses, .. } => {
                *accesses = vec![Access {
                    target: *from,
                    next: Use::CopySource,
                    discard: false,
                }];
            }
        }
    }
}
