//! Step names, as `--stats` and the benchmarks print them, and step kinds, which tests,
//! benchmarks and `Stats::steps` select steps by (a name is for people and may change).

use super::{Stencilled, Step, TransparentPart};
use crate::plan::FramePacket;
use std::fmt;

/// A step's name as `--stats` and the benchmarks print it: a step that evaluates lights
/// starts with `lighting`, a fused step says what it covers.
pub struct StepName<'a>(pub &'a Step, pub &'a FramePacket);

impl fmt::Display for StepName<'_> {
    /// A step of a mirror's reflected view ends with " in mirror N".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.name(f)?;
        let packet = self.1;
        match self
            .0
            .view()
            .filter(|&v| packet.views[v as usize].in_mirror)
        {
            Some(v) => write!(f, " in mirror {}", packet.scene_view_ordinal(v) - 1),
            None => Ok(()),
        }
    }
}

impl StepName<'_> {
    fn name(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let packet = self.1;
        match *self.0 {
            Step::ShadowMap { job } => {
                let j = &packet.layer_jobs[job];
                write!(f, "shadow map: light {} layer {job}", j.scene_light)
            }
            Step::DepthAmbient { gbuffer: false, .. } => f.write_str("depth + ambient"),
            Step::DepthAmbient { gbuffer: true, .. } => f.write_str("depth + ambient + G-buffer"),
            Step::Background { .. } => f.write_str("background: environment"),
            Step::ForwardEncoded {
                lights: Some(set), ..
            } => write!(f, "lighting: ambient + {} + encode", Lights(set.count)),
            Step::ForwardEncoded { lights: None, .. } => f.write_str("depth + ambient + encode"),
            Step::StencilVolumes { volume_light, .. } => write!(
                f,
                "light {}: stencil volumes",
                packet.volume_lights[volume_light].scene_light
            ),
            Step::StencilPlanar { planar_light, .. } => write!(
                f,
                "light {}: stencil planar shadows",
                packet.planar_lights[planar_light].scene_light
            ),
            Step::DarkenPlanar { planar_light, .. } => write!(
                f,
                "light {}: darken planar shadows",
                packet.planar_lights[planar_light].scene_light
            ),
            Step::MarkMirror { mirror } => write!(f, "mirror {mirror}: mark + reset depth"),
            Step::CompositeMirror { mirror } => write!(f, "mirror {mirror}: composite"),
            Step::Lighting {
                scene_light: Some(l),
                stencilled: true,
                ..
            } => write!(f, "lighting: light {l} where stencil = 0"),
            Step::Lighting {
                scene_light: Some(l),
                stencilled: false,
                ..
            } => write!(f, "lighting: light {l}"),
            Step::Lighting { lights, .. } => write!(f, "lighting: {}", Lights(lights.count)),
            Step::Encode { lights: Some(set) } => {
                write!(f, "lighting: {} + encode", Lights(set.count))
            }
            Step::Transparency {
                part: Some(part), ..
            } => write!(f, "lighting: {}", Part(part)),
            Step::TransparentDepth {
                part: part @ TransparentPart::Object(_),
                ..
            } => write!(f, "{}: nearest depth", Part(part)),
            Step::TransparentDepth { part, .. } => write!(f, "{}: peel depth", Part(part)),
            Step::CountLayers { .. } => f.write_str("transparent layers: count + readback copy"),
            Step::GlassShadows { light, part, .. } => {
                let l = light.scene_light(packet);
                match light {
                    Stencilled::Volume(_) => {
                        write!(f, "light {l}: stencil volumes, {}", Part(part))
                    }
                    Stencilled::Planar(_) => {
                        write!(f, "light {l}: stencil planar shadows, {}", Part(part))
                    }
                }
            }
            Step::Transparency {
                peel_layers: 0,
                view,
                ..
            } => write!(
                f,
                "lighting: {} transparent, sorted",
                packet.transparent_of(view).len()
            ),
            Step::Transparency {
                peel_layers, view, ..
            } => write!(
                f,
                "lighting: {} transparent, {peel_layers} layers peeled",
                packet.transparent_of(view).len()
            ),
            Step::Encode { lights: None } if packet.output().samples > 1 => {
                f.write_str("resolve + encode")
            }
            Step::Encode { lights: None } => f.write_str("encode"),
            Step::ReadStencil => f.write_str("stencil readback copy"),
            Step::ReadLinear if packet.output().samples > 1 => {
                f.write_str("resolve + linear readback copy")
            }
            Step::ReadLinear => f.write_str("linear readback copy"),
            Step::Readback => f.write_str("readback copy"),
        }
    }
}

/// What a step is, as a value: its `Step` variant with what tells its uses apart (which
/// scene light, with a G-buffer or not, peeled or sorted), the same on every backend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StepKind {
    ShadowMap {
        scene_light: usize,
    },
    DepthAmbient {
        gbuffer: bool,
    },
    Background,
    /// `lights`: the step adds lights (named "lighting: ambient + ..."), not the ambient
    /// term alone.
    ForwardEncoded {
        lights: bool,
    },
    StencilVolumes {
        scene_light: usize,
    },
    StencilPlanar {
        scene_light: usize,
    },
    DarkenPlanar {
        scene_light: usize,
    },
    MarkMirror,
    CompositeMirror,
    /// `scene_light`: a stencilled or darkened light's own step, `None` the plain lights'.
    Lighting {
        scene_light: Option<usize>,
        stencilled: bool,
        deferred: bool,
    },
    /// `part`: one part of the transparent surfaces (shadows on glass), not all of them.
    Transparency {
        peeled: bool,
        part: bool,
    },
    TransparentDepth {
        peeled: bool,
    },
    CountLayers,
    GlassShadows {
        scene_light: usize,
        peeled: bool,
    },
    /// `fused`: the plain lights are added from the G-buffer in the same step.
    Encode {
        fused: bool,
    },
    ReadStencil,
    Readback,
    ReadLinear,
}

impl StepKind {
    pub fn of(step: &Step, packet: &FramePacket) -> StepKind {
        match *step {
            Step::ShadowMap { job } => StepKind::ShadowMap {
                scene_light: packet.layer_jobs[job].scene_light,
            },
            Step::DepthAmbient { gbuffer, .. } => StepKind::DepthAmbient { gbuffer },
            Step::Background { .. } => StepKind::Background,
            Step::ForwardEncoded { lights, .. } => StepKind::ForwardEncoded {
                lights: lights.is_some(),
            },
            Step::StencilVolumes { volume_light, .. } => StepKind::StencilVolumes {
                scene_light: packet.volume_lights[volume_light].scene_light,
            },
            Step::StencilPlanar { planar_light, .. } => StepKind::StencilPlanar {
                scene_light: packet.planar_lights[planar_light].scene_light,
            },
            Step::DarkenPlanar { planar_light, .. } => StepKind::DarkenPlanar {
                scene_light: packet.planar_lights[planar_light].scene_light,
            },
            Step::MarkMirror { .. } => StepKind::MarkMirror,
            Step::CompositeMirror { .. } => StepKind::CompositeMirror,
            Step::Lighting {
                scene_light,
                stencilled,
                surfaces,
                ..
            } => StepKind::Lighting {
                scene_light,
                stencilled,
                deferred: surfaces == super::Surfaces::Deferred,
            },
            Step::Transparency {
                peel_layers, part, ..
            } => StepKind::Transparency {
                peeled: peel_layers > 0,
                part: part.is_some(),
            },
            Step::TransparentDepth { part, .. } => StepKind::TransparentDepth {
                peeled: part.peeled(),
            },
            Step::CountLayers { .. } => StepKind::CountLayers,
            Step::GlassShadows { light, part, .. } => StepKind::GlassShadows {
                scene_light: light.scene_light(packet),
                peeled: part.peeled(),
            },
            Step::Encode { lights } => StepKind::Encode {
                fused: lights.is_some(),
            },
            Step::ReadStencil => StepKind::ReadStencil,
            Step::Readback => StepKind::Readback,
            Step::ReadLinear => StepKind::ReadLinear,
        }
    }

    /// Whether the step evaluates lights: the steps whose names start with "lighting".
    pub fn evaluates_lights(self) -> bool {
        matches!(
            self,
            StepKind::Lighting { .. }
                | StepKind::Transparency { .. }
                | StepKind::ForwardEncoded { lights: true }
                | StepKind::Encode { fused: true }
        )
    }
}

/// "transparent layer 2", "transparent object 0", "transparent nearer than the layers".
struct Part(TransparentPart);

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            TransparentPart::Layer(l) => write!(f, "transparent layer {l}"),
            TransparentPart::Nearer => f.write_str("transparent nearer than the layers"),
            TransparentPart::Object(i) => write!(f, "transparent object {i}"),
        }
    }
}

/// "1 light", "16 lights".
struct Lights(u32);

impl fmt::Display for Lights {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            1 => f.write_str("1 light"),
            n => write!(f, "{n} lights"),
        }
    }
}
