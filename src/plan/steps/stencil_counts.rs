//! The stencil counts of the lights whose shadows the stencil resolves, as passes: a volume
//! light's (D3) and a planar light's (D1), against the scene's depth or the glass depth.

use super::passes::{call, clear_counts, one_light};
use crate::plan::draw::Draw;
use crate::plan::packet::FramePacket;
use crate::plan::pass::{Attachment, DrawCall, DrawList, Geometry, Lights, Load, Pass};
use crate::plan::pipeline_key::Program;
use crate::plan::preset::Preset;
use crate::plan::targets::Target;

/// D3: `volume_light`'s volumes counted in view `view` against `depth` (the scene's, or
/// the glass depth); `clear_first` zeroes the counts first. The clear too is scissored to
/// the light's bounds.
pub(super) fn volume_count(
    packet: &FramePacket,
    (volume_light, view, clear_first): (usize, u32, bool),
    scissor: Option<[u32; 4]>,
    depth: Target,
) -> Pass {
    let light = &packet.volume_lights[volume_light];
    let preset = match light.depth_pass {
        true => Preset::VolumeDepthPass,
        false => Preset::VolumeDepthFail,
    };
    let mut draws: Vec<DrawCall> = clear_first
        .then(|| clear_counts(view))
        .into_iter()
        .collect();
    draws.push(call(
        Program::Volume,
        (preset, false),
        Lights::Output,
        Geometry::Volumes { volume_light },
        view,
        one_light(packet.gpu_light[light.scene_light]),
    ));
    Pass {
        scissor,
        ..Pass::new(vec![], Some(Attachment::new(depth, Load::Keep)), draws)
    }
}

/// D1: `planar_light`'s shadows counted in view `view` against `depth`, on each of its
/// receivers that `receiver` gives a draw for (the draw that wrote its depth there):
/// its visible pixels marked with the planar bit, every other caster flattened onto its
/// plane counted once where the bit is set, the bit cleared again.
pub(super) fn planar_count(
    packet: &FramePacket,
    (planar_light, view, clear_first): (usize, u32, bool),
    receiver: &dyn Fn(u32) -> Option<Draw>,
    depth: Target,
) -> Pass {
    let light = &packet.planar_lights[planar_light];
    let push = one_light(packet.gpu_light[light.scene_light]);
    let ordinal = packet.scene_view_ordinal(view);
    let mut draws: Vec<DrawCall> = clear_first
        .then(|| clear_counts(view))
        .into_iter()
        .collect();
    let shadow = Preset::PlanarShadow {
        clip: packet.planar_clip,
        lift: packet.planar_lift,
    };
    for r in &light.receivers {
        let Some(draw) = receiver(r.object) else {
            continue;
        };
        // The receiver marked and unmarked with the culling its depth was drawn with, so
        // exactly its visible pixels pass depth EQUAL; between them every other caster
        // flattened onto its plane.
        let mark = |preset| {
            call(
                Program::SurfaceDepthStencil,
                (preset, false),
                Lights::Output,
                Geometry::Objects(DrawList::One(draw)),
                view,
                push,
            )
        };
        draws.push(mark(Preset::PlanarMarkReceiver));
        draws.push(call(
            Program::PlanarShadow,
            (shadow, false),
            Lights::Output,
            Geometry::Objects(DrawList::Casters {
                except: Some(r.object),
            }),
            r.view(ordinal),
            push,
        ));
        draws.push(mark(Preset::PlanarUnmarkReceiver));
    }
    Pass::new(vec![], Some(Attachment::new(depth, Load::Keep)), draws)
}
