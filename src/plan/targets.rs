//! The images a frame renders into, as the plan needs them: [`TargetSize`] decides which
//! exist and how large, for every backend.

use super::packet::FramePacket;
use super::steps::{FramePlan, Step};

/// What decides a frame's targets: a change of any of these makes them again, and only
/// them (a larger set, made once, serves a frame that needs less: [`TargetSize::holds`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TargetSize {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// A multi-step frame: the scene depth has the stencil and the steps add into the HDR
    /// target (the one-pass frame has neither).
    pub stencil: bool,
    pub gbuffer: bool,
    /// A mirror's reflection is drawn (L1): a second HDR target holds it.
    pub reflection: bool,
    /// T4 `exact` peels transparent layers: a peel layer holds one layer's depth.
    pub peel: bool,
    /// The linear image is read back at 4 samples: a 1-sample target holds their average.
    pub linear: bool,
}

impl TargetSize {
    pub fn of(plan: &FramePlan, packet: &FramePacket) -> TargetSize {
        let output = packet.output();
        TargetSize {
            width: output.width,
            height: output.height,
            samples: output.samples,
            stencil: plan.needs_stencil(),
            gbuffer: plan.needs_gbuffer(),
            reflection: plan.needs_reflection(),
            peel: plan.needs_peel_layer(),
            linear: output.samples > 1 && plan.steps.contains(&Step::ReadLinear),
        }
    }

    /// Whether targets made for `self` serve a frame that needs `needed`: the same size,
    /// samples and depth format, and every optional target it needs (one made once stays,
    /// so that a debug view's frame does not make them all again).
    pub fn holds(&self, needed: &TargetSize) -> bool {
        let has = |mine: bool, asked: bool| mine || !asked;
        (self.width, self.height, self.samples, self.stencil)
            == (needed.width, needed.height, needed.samples, needed.stencil)
            && has(self.gbuffer, needed.gbuffer)
            && has(self.reflection, needed.reflection)
            && has(self.peel, needed.peel)
            && has(self.linear, needed.linear)
    }
}
