//! The planner with transparent surfaces (T2-T4): which draws are transparent, their
//! far-to-near order in each scene view, the sorted triangles, and where the transparency
//! step sits in the frame.

use super::{light, plan, scene};
use crate::codes::DebugView;
use crate::geometry::primitives;
use crate::plan::steps::{Stencilled, TransparentPart};
use crate::plan::{FramePlan, Request, Step, StepKind, TransparentBlend, CAMERA_VIEW};
use crate::scene::{
    Material, Object, Scene, ShadowTechnique, SortMode, Transparency, TransparencyOrder,
};
use glam::{Mat4, Vec2, Vec3};
use std::sync::Arc;

/// The planner's scene (floor 0, sphere 1) with three transparent quads facing the camera
/// (at z = 6) at z = -1, 2 and 0.5 (objects 2, 3, 4), the middle one filtered.
fn with_panes() -> Scene {
    let mut s = scene(vec![light(ShadowTechnique::Pcf, 1.0)], 1);
    let glass = |transparency, filter| Material {
        transmission: 0.5,
        transparency,
        filter,
        ..Material::default()
    };
    s.materials
        .push(glass(Transparency::Interpolated, Vec3::ONE));
    s.materials
        .push(glass(Transparency::Filtered, Vec3::new(1.0, 0.5, 0.25)));
    for (z, material) in [(-1.0, 1), (2.0, 2), (0.5, 1)] {
        let model = Mat4::from_translation(Vec3::new(0.0, 1.0, z))
            * Mat4::from_rotation_x(90f32.to_radians());
        let mut o = Object::new(
            "pane",
            Arc::new(primitives::plane(Vec2::splat(1.0))),
            model,
            material,
        );
        o.casts_shadows = false;
        s.objects.push(o);
    }
    s
}

#[test]
fn transparent_draws_leave_the_opaque_ones_and_go_far_to_near() {
    let s = with_panes();
    let (packet, _) = plan(&s, &Request::default());
    let opaque: Vec<u32> = packet.draws.iter().map(|d| d.object).collect();
    assert_eq!(opaque, vec![1, 0]);
    // Every object is a possible caster; the panes are filtered out by casts_shadows later.
    assert_eq!(packet.casters.len(), 5);
    let order: Vec<u32> = packet.transparent.iter().map(|t| t.draw.object).collect();
    assert_eq!(
        order,
        vec![2, 4, 3],
        "z = -1, 0.5, 2: farthest from the camera first"
    );
    // T2's blend constant is k_t, T3's k_t O_t.
    assert_eq!(
        packet.transparent[0].blend,
        TransparentBlend {
            equation: Transparency::Interpolated,
            constant: [0.5, 0.5, 0.5, 0.0],
            per_pixel: false,
        }
    );
    assert_eq!(
        packet.transparent[2].blend.constant,
        [0.5, 0.25, 0.125, 0.0]
    );
    assert!(packet.transparent.iter().all(|t| t.sorted_first.is_none()));
    assert_eq!(packet.peel_layers, 0);
}

#[test]
fn sort_triangles_orders_a_mesh_far_to_near_in_a_list_of_its_own() {
    let mut s = with_panes();
    s.objects.truncate(2);
    let sphere = s.objects[1].clone();
    s.objects.push(Object {
        material: 1,
        sort: SortMode::Triangles,
        casts_shadows: false,
        ..sphere
    });
    let (packet, _) = plan(&s, &Request::default());
    let t = packet.transparent[0];
    assert_eq!(t.sorted_first, Some(0));
    assert_eq!(t.draw.first_index, 0);
    let mesh = &s.objects[2].mesh;
    let model = s.objects[2].model;
    assert_eq!(packet.sorted.triangles.len(), mesh.triangle_count());
    assert_eq!(packet.sorted.indices.len(), 3 * mesh.triangle_count());
    let camera = packet.views[CAMERA_VIEW as usize].view_proj;
    let depth = |k: u32| {
        let centroid: Vec3 = mesh
            .triangle(k as usize)
            .iter()
            .map(|&i| model.transform_point3(mesh.positions[i as usize]))
            .sum::<Vec3>()
            / 3.0;
        (camera * centroid.extend(1.0)).w
    };
    let depths: Vec<f32> = packet.sorted.triangles.iter().map(|&k| depth(k)).collect();
    assert!(depths.windows(2).all(|w| w[0] >= w[1]), "far to near");
    // Each sorted triangle's indices are its mesh's.
    for (n, &k) in packet.sorted.triangles.iter().enumerate() {
        assert_eq!(
            packet.sorted.indices[3 * n..3 * n + 3],
            mesh.triangle(k as usize)
        );
    }
    let mut all: Vec<u32> = packet.sorted.triangles.clone();
    all.sort();
    assert_eq!(all, (0..mesh.triangle_count() as u32).collect::<Vec<_>>());
}

#[test]
fn transparency_is_the_last_lit_step_and_needs_the_hdr_target() {
    let s = with_panes();
    let (packet, plan) = plan(&s, &Request::default());
    let names: Vec<String> = plan.names(&packet).collect();
    let tail: Vec<&str> = names[names.len() - 3..]
        .iter()
        .map(|n| n.as_str())
        .collect();
    assert_eq!(
        tail,
        ["lighting: 3 transparent, sorted", "encode", "readback copy"],
        "{names:?}"
    );
    // No one-pass frame: the composite needs the opaque scene's value to blend over.
    assert!(!plan
        .steps
        .iter()
        .any(|s| matches!(s, Step::ForwardEncoded { .. })));
    let Some(Step::Transparency { lights, .. }) = plan
        .steps
        .iter()
        .find(|s| matches!(s, Step::Transparency { .. }))
    else {
        panic!("a transparency step");
    };
    // Every light, the PCF one's map included (rendered first).
    assert_eq!(lights.map(|l| (l.first, l.count)), Some((0, 1)));
    assert!(names[0].starts_with("shadow map"));
}

#[test]
fn exact_peels_at_most_the_configured_layers() {
    let mut s = with_panes();
    s.render.transparency_order = TransparencyOrder::Exact;
    let (packet, steps) = plan(&s, &Request::default());
    // Three quads of two triangles: at most six layers anywhere.
    assert_eq!(packet.peel_layers, 6);
    assert!(steps.needs_peel_layer());
    let sphere = s.objects[1].clone();
    s.objects.push(Object {
        material: 1,
        casts_shadows: false,
        ..sphere
    });
    let (packet, steps) = plan(&s, &Request::default());
    assert_eq!(packet.peel_layers, crate::config::TRANSPARENCY_PEEL_LAYERS);
    assert!(steps
        .names(&packet)
        .any(|n| n == "lighting: 4 transparent, 8 layers peeled"));
}

#[test]
fn debug_views_show_transparent_surfaces_as_opaque_ones() {
    let s = with_panes();
    let options = Request {
        debug: Some(DebugView::Normals),
        debug_light: 0,
        ..Request::default()
    };
    let (packet, plan) = plan(&s, &options);
    assert!(packet.transparent.is_empty());
    assert_eq!(packet.draws.len(), 5);
    assert!(!plan
        .steps
        .iter()
        .any(|s| matches!(s, Step::Transparency { .. })));
}

#[test]
fn a_mirror_composites_its_own_view_s_transparency_before_its_reflection() {
    let mut s = with_panes();
    super::mirror::add_mirror(&mut s);
    let (packet, plan) = plan(&s, &Request::default());
    let names: Vec<String> = plan.names(&packet).collect();
    let at = |n: &str| {
        names
            .iter()
            .position(|x| x == n)
            .unwrap_or_else(|| panic!("{n}: {names:?}"))
    };
    assert!(at("lighting: 3 transparent, sorted in mirror 0") < at("mirror 0: composite"));
    assert!(at("mirror 0: composite") < at("lighting: 3 transparent, sorted"));
    // Seen from the reflected eye (z = -10) the pane at z = 2 is the farthest.
    let m = &packet.mirrors[0];
    let order: Vec<u32> = m.transparent.iter().map(|t| t.draw.object).collect();
    assert_eq!(order, vec![3, 4, 2]);
}

/// Shadows on glass: with a volume and a planar light, `sorted` gives each transparent
/// object, far to near, its nearest depth, both lights counted against it (the glass depth
/// cleared once, so the second light zeroes the first's counts) and its own shading step;
/// every stencilled light has its layer of the glass-lit mask.
#[test]
fn stencilled_lights_count_against_each_transparent_object_in_sorted_order() {
    let mut s = with_panes();
    s.lights = vec![
        light(ShadowTechnique::Planar, -1.0),
        light(ShadowTechnique::Pcf, 0.0),
        light(ShadowTechnique::Volume, 1.0),
    ];
    let (packet, plan) = plan(&s, &Request::default());
    let glass: Vec<Step> = plan
        .steps
        .iter()
        .copied()
        .skip_while(|s| !matches!(s, Step::TransparentDepth { .. }))
        .take_while(|s| !matches!(s, Step::Encode { .. } | Step::Readback))
        .collect();
    // Volume lights first, then planar ones (as the opaque scene's stencilled steps).
    let mut expected = vec![];
    for i in 0..3 {
        let part = TransparentPart::Object(i);
        expected.push(Step::TransparentDepth {
            view: CAMERA_VIEW,
            part,
        });
        for (n, light) in [Stencilled::Volume(0), Stencilled::Planar(0)]
            .into_iter()
            .enumerate()
        {
            expected.push(Step::GlassShadows {
                view: CAMERA_VIEW,
                light,
                part,
                clear_first: n > 0,
            });
        }
        expected.push(Step::Transparency {
            view: CAMERA_VIEW,
            lights: Some(crate::plan::LightSet::of(&packet, 0, 3)),
            peel_layers: 0,
            part: Some(part),
        });
    }
    assert_eq!(glass, expected);
    // The mask's layers: the stencilled lights after the plain one, in GPU order.
    let size = plan.target_size(&packet);
    assert_eq!((size.glass_layers, size.glass_depth), (2, true));
    assert_eq!(Stencilled::Planar(0).glass_layer(&packet), 0);
    assert_eq!(Stencilled::Volume(0).glass_layer(&packet), 1);
    assert_eq!(packet.lights[packet.gpu_light[2] as usize].shadow[0], 1);
}

/// `exact`: each peeled layer's depth, then both lights counted against it (the scene's
/// counts always zeroed first), then the layer; what lies nearer last, with no depth of
/// its own. No glass depth target: the layers are the scene's depth.
#[test]
fn stencilled_lights_count_against_each_peeled_layer_in_exact_order() {
    let mut s = with_panes();
    s.render.transparency_order = TransparencyOrder::Exact;
    s.lights = vec![light(ShadowTechnique::Volume, 1.0)];
    let (packet, plan) = plan(&s, &Request::default());
    let layers = packet.peel_layers;
    assert_eq!(layers, 6, "three quads of two triangles");
    let kinds = plan.kinds(&packet);
    let count = |k: StepKind| kinds.iter().filter(|&&x| x == k).count() as u32;
    assert_eq!(count(StepKind::TransparentDepth { peeled: true }), layers);
    let glass = StepKind::GlassShadows {
        scene_light: 0,
        peeled: true,
    };
    assert_eq!(count(glass), layers);
    let shade = StepKind::Transparency {
        peeled: true,
        part: true,
    };
    assert_eq!(count(shade), layers + 1);
    assert!(plan.steps.iter().all(|s| match s {
        Step::GlassShadows { clear_first, .. } => *clear_first,
        _ => true,
    }));
    let size = plan.target_size(&packet);
    assert_eq!((size.glass_layers, size.glass_depth), (1, false));
}

/// Without stencilled lights the transparent surfaces stay one step, and no mask is made.
#[test]
fn without_stencilled_lights_transparency_is_one_step() {
    let (packet, plan) = plan(&with_panes(), &Request::default());
    let kinds = plan.kinds(&packet);
    assert!(kinds.contains(&StepKind::Transparency {
        peeled: false,
        part: false
    }));
    assert_eq!(plan.target_size(&packet).glass_layers, 0);
}

/// The scissors of a step's passes that draw `program`, in order.
fn scissors_of(
    works: &[crate::plan::Work],
    program: crate::plan::Program,
) -> Vec<Option<[u32; 4]>> {
    works
        .iter()
        .filter_map(|w| match w {
            crate::plan::Work::Render(p) if p.draws.iter().any(|d| d.program == program) => {
                Some(p.scissor)
            }
            _ => None,
        })
        .collect()
}

/// T4 `exact` stops when the layers do: a layer-count step before the first layer, every
/// layer to the cap until its counts are read, then as many as the deepest pixel has,
/// each drawn inside the bounds of the pixels that have it; the steps before the count are
/// those of the first plan, so a backend goes on recording after it.
#[test]
fn exact_peels_as_many_layers_as_the_counts_found_each_where_it_is() {
    use crate::plan::{PeelCounts, Program};
    let mut s = with_panes();
    s.render.transparency_order = TransparencyOrder::Exact;
    let (mut packet, first) = plan(&s, &Request::default());
    let (count, view) = first.next_count(0).expect("a layer-count step");
    assert_eq!(view, CAMERA_VIEW);
    let transparency = first
        .steps
        .iter()
        .position(|s| matches!(s, Step::Transparency { .. }))
        .expect("a transparency step");
    assert_eq!(count + 1, transparency, "counted just before the layers");
    assert_eq!(
        first.steps[transparency],
        Step::Transparency {
            view,
            lights: Some(crate::plan::LightSet::of(&packet, 0, 1)),
            peel_layers: 6,
            part: None,
        }
    );
    let (b0, b1) = ([10, 20, 30, 40], [15, 25, 5, 5]);
    packet.set_peel_counts(
        view,
        PeelCounts {
            layers: vec![b0, b1],
            nearer: None,
        },
    );
    let second = FramePlan::new(&packet, &Request::default());
    assert_eq!(second.steps[..=count], first.steps[..=count]);
    assert!(second.next_count(count + 1).is_none());
    let works = second.works(&packet);
    let step = &works[transparency];
    // Two layers, each peeled and shaded in its bounds; nothing nearer is left.
    assert_eq!(scissors_of(step, Program::PeelDepth), [Some(b0), Some(b1)]);
    assert_eq!(scissors_of(step, Program::PeelStore), [Some(b0), Some(b1)]);
    assert_eq!(
        scissors_of(step, Program::Transparent),
        [Some(b0), Some(b1)]
    );
    assert!(second
        .names(&packet)
        .any(|n| n == "lighting: 3 transparent, 2 layers peeled"));
    // More fragments than the cap somewhere: the nearer ones composited there, sorted.
    let deep = PeelCounts {
        layers: vec![b0; 6],
        nearer: Some(b1),
    };
    packet.set_peel_counts(view, deep);
    let works = FramePlan::new(&packet, &Request::default()).works(&packet);
    let shaded = scissors_of(&works[transparency], Program::Transparent);
    assert_eq!(shaded.len(), 7);
    assert_eq!(shaded[6], Some(b1));
    // No transparent fragment in front of the opaque scene: nothing after the count.
    packet.set_peel_counts(view, PeelCounts::default());
    let none = FramePlan::new(&packet, &Request::default());
    assert!(!none
        .kinds(&packet)
        .iter()
        .any(|k| matches!(k, StepKind::Transparency { .. })));
    assert_eq!(none.steps[count], Step::CountLayers { view });
}

/// With stencilled lights (shadows on glass) the layers are steps of their own: as many
/// as were counted, each depth peeled in its bounds, and the step for what lies nearer
/// only where something does.
#[test]
fn counted_layers_bound_the_shadows_on_glass_steps_too() {
    use crate::plan::{PeelCounts, Program};
    let mut s = with_panes();
    s.render.transparency_order = TransparencyOrder::Exact;
    s.lights = vec![light(ShadowTechnique::Volume, 1.0)];
    let (mut packet, _) = plan(&s, &Request::default());
    let b = [1, 2, 3, 4];
    packet.set_peel_counts(
        CAMERA_VIEW,
        PeelCounts {
            layers: vec![b; 3],
            nearer: None,
        },
    );
    let plan = FramePlan::new(&packet, &Request::default());
    let kinds = plan.kinds(&packet);
    let count = |k: StepKind| kinds.iter().filter(|&&x| x == k).count();
    assert_eq!(count(StepKind::CountLayers), 1);
    assert_eq!(count(StepKind::TransparentDepth { peeled: true }), 3);
    let shade = StepKind::Transparency {
        peeled: true,
        part: true,
    };
    assert_eq!(count(shade), 3, "no step for what lies nearer");
    let works = plan.works(&packet);
    for (step, works) in plan.steps.iter().zip(&works) {
        if let Step::TransparentDepth { .. } = step {
            assert_eq!(scissors_of(works, Program::PeelDepth), [Some(b)]);
        }
    }
}
