//! The planner with L1 mirrors: the reflected view, its draws, and the steps each mirror
//! adds once the camera's view is lit.

use super::{light, plan, scene};
use crate::geometry::planar::{project, reflect_point, shadow_matrix};
use crate::geometry::primitives;
use crate::plan::{FrontFace, Request, Step};
use crate::scene::{Material, Object, Scene, ShadowTechnique};
use glam::{Mat4, Vec2, Vec3, Vec4};
use std::sync::Arc;

/// The planner's test scene with a mirror at z = -2 facing the camera (at z = 6): a plane
/// stood up by a rotation of 90 degrees about x (its normal +y turns to +z).
fn with_mirror(lights: Vec<crate::scene::Light>, msaa: u32) -> Scene {
    let mut s = scene(lights, msaa);
    add_mirror(&mut s);
    s
}

/// Adds a mirror material and a 4 x 2 mirror at z = -2 facing +z (the camera) to `s`.
pub(super) fn add_mirror(s: &mut Scene) {
    s.materials.push(Material {
        mirror: true,
        ..Material::default()
    });
    let model = Mat4::from_translation(Vec3::new(0.0, 1.0, -2.0))
        * Mat4::from_rotation_x(90f32.to_radians());
    s.objects.push(Object::new(
        "mirror",
        Arc::new(primitives::plane(Vec2::new(4.0, 2.0))),
        model,
        s.materials.len() - 1,
    ));
}

#[test]
fn a_mirror_adds_a_reflected_view_with_its_own_lit_steps_after_the_cameras() {
    let mut s = with_mirror(
        vec![
            light(ShadowTechnique::Volume, -2.0),
            light(ShadowTechnique::None, 1.0),
            light(ShadowTechnique::Planar, 2.0),
        ],
        1,
    );
    s.objects[0].receives_planar_shadows = true;
    let (packet, plan) = plan(&s, &Request::default());
    let names: Vec<String> = plan.names(&packet).collect();
    assert_eq!(
        names,
        [
            "depth + ambient + G-buffer",
            "lighting: 1 light",
            "light 0: stencil volumes",
            "lighting: light 0 where stencil = 0",
            "light 2: stencil planar shadows",
            "lighting: light 2 where stencil = 0",
            "mirror 0: mark + reset depth",
            "depth + ambient + G-buffer in mirror 0",
            "lighting: 1 light in mirror 0",
            "light 0: stencil volumes in mirror 0",
            "lighting: light 0 where stencil = 0 in mirror 0",
            "light 2: stencil planar shadows in mirror 0",
            "lighting: light 2 where stencil = 0 in mirror 0",
            "mirror 0: composite",
            // The reflection overwrote the G-buffer on the mirror: no lights in the encode.
            "encode",
            "readback copy",
        ]
    );
    assert!(plan.needs_reflection());
    // In the mirror every stencil step zeroes the counts the camera's steps left.
    let in_mirror_clears: Vec<bool> =
        plan.steps
            .iter()
            .filter(|s| s.view() == Some(packet.mirrors[0].view))
            .filter_map(|s| match s {
                Step::StencilVolumes { clear_first, .. }
                | Step::StencilPlanar { clear_first, .. } => Some(*clear_first),
                _ => None,
            })
            .collect();
    assert_eq!(in_mirror_clears, vec![true, true]);

    // L1: the reflected view sees the world through x' = x - 2 (n . x + d) n.
    let m = &packet.mirrors[0];
    assert_eq!(m.draw.object, 2);
    assert!(
        (m.plane - Vec4::new(0.0, 0.0, 1.0, 2.0)).length() < 1e-6,
        "{}",
        m.plane
    );
    let camera = packet.views[0];
    let v = packet.views[m.view as usize];
    assert!(v.in_mirror);
    assert_eq!(v.front_face, FrontFace::Clockwise);
    assert_eq!(v.clip_plane, m.plane);
    assert!(
        (v.eye - Vec3::new(0.0, 3.0, -10.0)).length() < 1e-5,
        "{}",
        v.eye
    );
    let x = Vec3::new(0.3, 0.7, 1.1);
    let through_mirror = v.view_proj.project_point3(x);
    let reflected = camera.view_proj.project_point3(reflect_point(m.plane, x));
    assert!((through_mirror - reflected).length() < 1e-5);
    // The mirror is not in its own reflection; everything else is, in the packet's order.
    let objects: Vec<u32> = m.draws.iter().map(|d| d.object).collect();
    let expected: Vec<u32> = packet
        .draws
        .iter()
        .map(|d| d.object)
        .filter(|&o| o != 2)
        .collect();
    assert_eq!(objects, expected);
    assert_eq!(packet.draws_of(m.view).len(), packet.draws.len() - 1);

    // The floor's planar shadow is flattened once per scene view: through the mirror too.
    let r = packet.planar_lights[0].receivers[0];
    let flattened = packet.views[r.view(1) as usize];
    assert!(flattened.in_mirror);
    let shadow = project(
        &shadow_matrix(flattened.clip_plane, Vec3::new(2.0, 4.0, 1.0).extend(1.0)),
        x,
    );
    assert!(
        (flattened.view_proj.project_point3(x) - v.view_proj.project_point3(shadow)).length()
            < 1e-4
    );
}

#[test]
fn plain_lights_alone_still_draw_the_mirror_at_one_sample() {
    let s = with_mirror(vec![light(ShadowTechnique::None, 1.0)], 1);
    let (packet, plan) = plan(&s, &Request::default());
    let names: Vec<String> = plan.names(&packet).collect();
    let expected = [
        "depth + ambient + G-buffer",
        "lighting: 1 light",
        "mirror 0: mark + reset depth",
        "depth + ambient + G-buffer in mirror 0",
        "lighting: 1 light in mirror 0",
        "mirror 0: composite",
        "encode",
        "readback copy",
    ];
    assert_eq!(names, expected);
}

#[test]
fn no_reflection_behind_a_one_sided_mirror_on_a_non_plane_or_in_a_debug_view() {
    let behind = {
        let mut s = with_mirror(vec![light(ShadowTechnique::None, 1.0)], 1);
        s.camera.position = Vec3::new(0.0, 3.0, -6.0);
        s
    };
    let two_sided_behind = {
        let mut s = behind.clone();
        s.materials[1].two_sided = true;
        s
    };
    let sphere = {
        let mut s = with_mirror(vec![light(ShadowTechnique::None, 1.0)], 1);
        s.objects[2].mesh = Arc::new(primitives::sphere(8, 4));
        s
    };
    let mirrors = |s: &Scene, options: Request| {
        let (packet, plan) = plan(s, &options);
        assert_eq!(plan.needs_reflection(), !packet.mirrors.is_empty());
        packet.mirrors.len()
    };
    assert_eq!(mirrors(&behind, Request::default()), 0);
    // Seen from behind, a two-sided mirror reflects that side: its plane turns around.
    assert_eq!(mirrors(&two_sided_behind, Request::default()), 1);
    let (packet, _) = plan(&two_sided_behind, &Request::default());
    assert!((packet.mirrors[0].plane - Vec4::new(0.0, 0.0, -1.0, -2.0)).length() < 1e-6);
    assert_eq!(mirrors(&sphere, Request::default()), 0);
    let debug = Request {
        debug: Some(crate::codes::DebugView::Normals),
        debug_light: 0,
        ..Request::default()
    };
    assert_eq!(
        mirrors(
            &with_mirror(vec![light(ShadowTechnique::None, 1.0)], 1),
            debug
        ),
        0
    );
}
