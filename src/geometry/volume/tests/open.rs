//! Open, inconsistent and unbalanced non-manifold meshes: the general rule counts the
//! surfaces crossed.

use super::check::check_mesh;
use super::*;
use crate::geometry::adjacency::test_meshes::{cube_with_doubled_face, load};
use crate::geometry::primitives;
use glam::Vec2;

#[test]
fn single_triangle_general_rule() {
    let m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
        ..Mesh::default()
    };
    let vm = check_mesh("triangle", &m, &standard_lights(), 30, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
    let mut out = Vec::new();
    for l in [
        VolumeLight::Point(Vec3::new(0.0, 3.0, 0.0)),
        VolumeLight::Point(Vec3::new(0.0, -3.0, 0.0)),
    ] {
        let s = vm.extract(l, &mut out);
        assert_eq!(
            (
                s.silhouette_edges,
                s.wall_quads,
                s.cap_triangles,
                s.volume_triangles
            ),
            (3, 3, 2, 8)
        );
    }
}

fn open_box() -> Mesh {
    // The unit cube without its +y face (face 3 of primitives::cube: axis 1, sign +).
    let mut m = primitives::cube();
    m.indices.drain(18..24);
    m
}

#[test]
fn open_box_counts_surfaces_crossed() {
    let mut lights = standard_lights();
    lights.push(point(0.0, 0.2, 0.0)); // inside the box
    let vm = check_mesh("open box", &open_box(), &lights, 40, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
    assert_eq!(vm.edge_stats().boundary_edges, 4);
}

#[test]
fn cube_with_a_flipped_triangle_uses_the_general_rule() {
    let mut m = primitives::cube();
    m.indices.swap(0, 1);
    let vm = check_mesh("cube, one triangle flipped", &m, &standard_lights(), 30, 40);
    assert_eq!(vm.rule(), VolumeRule::General);
}

#[test]
fn cube_with_a_doubled_face_is_unbalanced_and_uses_the_general_rule() {
    // No boundary edge, but the doubled face's outer edges are run twice one way and
    // once the other: not a closed oriented surface, so every triangle's prism.
    let vm = check_mesh(
        "cube, one face doubled",
        &cube_with_doubled_face(),
        &standard_lights(),
        30,
        40,
    );
    assert_eq!(vm.rule(), VolumeRule::General);
    assert_eq!(
        (
            vm.edge_stats().boundary_edges,
            vm.edge_stats().unbalanced_edges
        ),
        (0, 4)
    );
}

#[test]
fn closed_and_open_parts_use_their_own_rules() {
    let mut m = primitives::cube();
    let mut plane = primitives::plane(Vec2::splat(1.0));
    for p in &mut plane.positions {
        *p = *p * 1.5 + Vec3::new(0.3, -1.0, 0.0);
    }
    m.append(&plane);
    let vm = check_mesh("cube above a plane", &m, &standard_lights(), 40, 40);
    assert_eq!(vm.rule(), VolumeRule::Mixed);
}

#[test]
fn teapot_general_rule() {
    let mut lights = standard_lights();
    lights.push(directional(-0.2, 0.3, -1.0));
    let vm = check_mesh("teapot", load("utah_teapot_bezier.obj"), &lights, 40, 50);
    assert_ne!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn bunny_general_rule() {
    let lights = [
        point(0.05, 1.2, 0.1),
        point(-0.55, 0.1, 0.45),
        directional(0.6, -1.0, 0.35),
    ];
    let vm = check_mesh("bunny", load("stanford_bunny.obj"), &lights, 30, 60);
    assert_ne!(vm.rule(), VolumeRule::Closed);
}
