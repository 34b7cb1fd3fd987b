//! The planner with transparent surfaces (T2-T4): which draws are transparent, their
//! far-to-near order in each scene view, the sorted triangles, and where the transparency
//! step sits in the frame.

use super::{light, plan, scene};
use crate::codes::DebugView;
use crate::geometry::primitives;
use crate::plan::{Request, Step, TransparentBlend, CAMERA_VIEW};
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
            constant: [0.5, 0.5, 0.5, 0.0]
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
