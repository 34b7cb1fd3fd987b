//! Step names, as `--stats` and the benchmarks print them.

use super::Step;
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
            Step::Readback => f.write_str("readback copy"),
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
