//! The pass descriptions the planner gives each step (`plan/steps/passes.rs`): what a step
//! attaches and how it loads it, what it samples, its presets and programs, and the
//! barriers that follow from what the passes declare.

use super::mirror::add_mirror;
use super::{light, plan, scene};
use crate::plan::{
    Access, Geometry, Load, Pass, Preset, Program, Request, Step, Target, Use, Work,
};
use crate::scene::{ShadowTechnique, VolumeMethod};

/// The render passes of the plan's first step for which `is` holds.
fn passes_of(works: &[Vec<Work>], steps: &[Step], is: impl Fn(&Step) -> bool) -> Vec<Pass> {
    steps
        .iter()
        .zip(works)
        .filter(|(s, _)| is(s))
        .flat_map(|(_, w)| w.iter())
        .filter_map(|w| match w {
            Work::Render(p) => Some(p.clone()),
            Work::Copy { .. } => None,
        })
        .collect()
}

#[test]
fn a_volume_lights_stencil_pass_has_no_colour_loads_depth_and_counts_depth_fail() {
    let mut s = scene(
        vec![
            light(ShadowTechnique::Volume, -2.0),
            light(ShadowTechnique::Volume, 2.0),
        ],
        4,
    );
    s.render.shadow_volume_method = VolumeMethod::ZFail;
    let (packet, plan) = plan(&s, &Request::default());
    let works = plan.works(&packet);
    let stencil = passes_of(&works, &plan.steps, |s| {
        matches!(s, Step::StencilVolumes { .. })
    });
    assert_eq!(stencil.len(), 2, "one pass per volume light");
    for (i, p) in stencil.iter().enumerate() {
        assert!(p.colors.is_empty(), "a stencil writer attaches no colour");
        let depth = p.depth.expect("the scene's depth-stencil");
        assert_eq!((depth.target, depth.load), (Target::Depth, Load::Keep));
        let volumes = p.draws.last().unwrap();
        assert_eq!(volumes.program, Program::Volume);
        assert_eq!(volumes.fixed.preset, Preset::VolumeDepthFail);
        assert!(matches!(volumes.geometry, Geometry::Volumes { .. }));
        // The second light first zeroes the counts the first one left.
        let clears = p
            .draws
            .iter()
            .filter(|d| d.fixed.preset == Preset::StencilClearCounts)
            .count();
        assert_eq!(clears, i, "light {i}");
        assert_eq!(
            p.accesses,
            vec![Access {
                target: Target::Depth,
                next: Use::DepthAttachment,
                discard: false
            }]
        );
    }
    // Each light's own lighting step reads the counts through its preset.
    let lit = passes_of(&works, &plan.steps, |s| {
        matches!(
            s,
            Step::Lighting {
                stencilled: true,
                ..
            }
        )
    });
    assert!(lit
        .iter()
        .all(|p| p.draws[0].fixed.preset == Preset::AdditiveLightStencilled));
}

#[test]
fn a_mirrors_composite_samples_the_reflection_target_into_the_hdr_target() {
    let mut s = scene(vec![light(ShadowTechnique::None, 1.0)], 1);
    add_mirror(&mut s);
    let (packet, plan) = plan(&s, &Request::default());
    let works = plan.works(&packet);
    let composite = passes_of(&works, &plan.steps, |s| {
        matches!(s, Step::CompositeMirror { .. })
    });
    // No transparency: the mirror's depth needs no restoring, one pass.
    assert_eq!(composite.len(), 1);
    let p = &composite[0];
    assert_eq!(p.reads, vec![Target::Reflection]);
    assert_eq!(p.colors.len(), 1);
    assert_eq!(
        (p.colors[0].target, p.colors[0].load),
        (Target::Hdr, Load::Keep)
    );
    assert_eq!(p.draws[0].fixed.preset, Preset::CompositeMirror);
    // ks is the mirror's own: its record is bound.
    let mirror = packet.mirrors[0].draw.object;
    assert_eq!(p.draws[0].geometry, Geometry::FullScreen { record: mirror });
    // The reflection target was written by the reflected view's steps, so it is read as
    // it was left: a barrier from its attachment use, nothing discarded.
    assert!(p.accesses.contains(&Access {
        target: Target::Reflection,
        next: Use::Sampled,
        discard: false
    }));
    // The reflected view's depth step draws into the reflection target over the depth the
    // mark reset, where the mirror bit is set.
    let reflected = passes_of(
        &works,
        &plan.steps,
        |s| matches!(s, Step::DepthAmbient { view, .. } if *view != 0),
    );
    let depth_step = &reflected[0];
    assert_eq!(depth_step.colors[0].target, Target::Reflection);
    assert_eq!(depth_step.depth.unwrap().load, Load::Keep);
    assert!(depth_step.draws[0].fixed.in_mirror);
    let size = plan.target_size(&packet);
    assert!(size.reflection && size.stencil);
}

#[test]
fn the_first_shadow_layer_discards_the_atlas_and_the_others_keep_it() {
    let s = scene(vec![light(ShadowTechnique::Map, 1.0)], 1);
    let (packet, plan) = plan(&s, &Request::default());
    let works = plan.works(&packet);
    let layers = passes_of(&works, &plan.steps, |s| matches!(s, Step::ShadowMap { .. }));
    // A point light: a cube of six layers, each cleared.
    assert_eq!(layers.len(), 6);
    for (i, p) in layers.iter().enumerate() {
        let depth = p.depth.unwrap();
        assert_eq!((depth.target, depth.layer), (Target::Atlas, Some(i as u32)));
        assert!(matches!(depth.load, Load::DepthStencil { .. }));
        assert_eq!(p.accesses[0].discard, i == 0, "layer {i}");
        assert_eq!(p.draws[0].program, Program::ShadowDepth);
    }
    // The one-pass frame samples the atlas the layers wrote.
    let frame = passes_of(&works, &plan.steps, |s| {
        matches!(s, Step::ForwardEncoded { .. })
    });
    assert!(frame[0].reads.contains(&Target::Atlas));
    assert!(frame[0].accesses.contains(&Access {
        target: Target::Atlas,
        next: Use::Sampled,
        discard: false
    }));
}
