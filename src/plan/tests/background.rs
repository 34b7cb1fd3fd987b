//! The planner with `background = "environment"`: the background step right after each
//! scene view's depth step, drawn where depth is still the far plane, into that view's
//! target, before any mirror mark or transparency; and never the one-pass frame.

use super::mirror::add_mirror;
use super::{light, plan, scene};
use crate::environment::Environment;
use crate::plan::{Load, Preset, Program, Request, Step, StepKind, Target, Work};
use crate::scene::ShadowTechnique;
use glam::Vec3;

fn with_environment_background(mirror: bool) -> crate::scene::Scene {
    let mut s = scene(vec![light(ShadowTechnique::None, 1.0)], 1);
    s.environment = Some(Environment::Uniform {
        radiance: Vec3::splat(0.5),
    });
    s.render.background_environment = true;
    if mirror {
        add_mirror(&mut s);
    }
    s
}

#[test]
fn each_scene_view_draws_the_environment_after_its_depth_step_over_the_far_plane() {
    let s = with_environment_background(true);
    let (packet, plan) = plan(&s, &Request::default());
    let steps = &plan.steps;
    let mirror_view = packet.mirrors[0].view;
    for view in [0, mirror_view] {
        let depth = steps
            .iter()
            .position(|s| matches!(s, Step::DepthAmbient { view: v, .. } if *v == view))
            .unwrap();
        assert_eq!(steps[depth + 1], Step::Background { view }, "view {view}");
    }
    let camera_background = steps
        .iter()
        .position(|s| *s == Step::Background { view: 0 });
    let mark = steps
        .iter()
        .position(|s| matches!(s, Step::MarkMirror { .. }));
    assert!(camera_background < mark, "before the mirror's depth reset");
    let works = plan.works(&packet);
    for (step, works) in steps.iter().zip(&works) {
        let Step::Background { view } = *step else {
            continue;
        };
        let [Work::Render(p)] = works.as_slice() else {
            panic!("one pass");
        };
        let target = match view == mirror_view {
            true => Target::Reflection,
            false => Target::Hdr,
        };
        assert_eq!((p.colors[0].target, p.colors[0].load), (target, Load::Keep));
        assert_eq!(p.depth.unwrap().load, Load::Keep);
        let call = &p.draws[0];
        assert_eq!(call.program, Program::Background);
        assert_eq!(call.fixed.preset, Preset::Background);
        assert_eq!(call.fixed.in_mirror, view == mirror_view);
        assert_eq!(call.view, view);
    }
}

#[test]
fn the_environment_background_takes_the_hdr_path_and_a_colour_background_does_not() {
    let kinds_of = |s: &crate::scene::Scene, request: &Request| {
        let (packet, p) = plan(s, request);
        p.kinds(&packet)
    };
    let s = with_environment_background(false);
    let kinds = kinds_of(&s, &Request::default());
    assert!(kinds.contains(&StepKind::Background));
    assert!(kinds.contains(&StepKind::Encode { fused: false }));
    let one_pass = |k: &StepKind| matches!(k, StepKind::ForwardEncoded { .. });
    assert!(!kinds.iter().any(one_pass));
    let mut colour = s.clone();
    colour.render.background_environment = false;
    let kinds = kinds_of(&colour, &Request::default());
    assert!(!kinds.contains(&StepKind::Background));
    assert!(kinds.iter().any(one_pass));
    // A debug view shows no background.
    let debug = Request {
        debug: Some(crate::codes::DebugView::Normals),
        ..Request::default()
    };
    assert!(!kinds_of(&s, &debug).contains(&StepKind::Background));
}
