//! Closed meshes: the closed rule counts 1 in shadow.

use super::check::check_mesh;
use super::*;
use crate::geometry::adjacency::test_meshes::load;
use crate::geometry::primitives;

#[test]
fn cube_closed_rule_counts_one_in_shadow() {
    let vm = check_mesh("cube", &primitives::cube(), &standard_lights(), 40, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
    // Light straight above: the bottom face (2 triangles) and the 4 side faces (8) face
    // away; caps both ways from 10 triangles, walls on the 4 top edges.
    let mut out = Vec::new();
    let s = vm.extract(VolumeLight::Point(Vec3::new(0.0, 5.0, 0.0)), &mut out);
    assert_eq!(
        (
            s.silhouette_edges,
            s.wall_quads,
            s.cap_triangles,
            s.volume_triangles
        ),
        (4, 4, 20, 28)
    );
    let s = vm.extract(
        VolumeLight::Directional(Vec3::new(0.0, -1.0, 0.0)),
        &mut out,
    );
    // Side faces are edge-on: only the bottom faces away. One cap, 4 one-triangle walls.
    assert_eq!(
        (
            s.silhouette_edges,
            s.wall_quads,
            s.cap_triangles,
            s.volume_triangles
        ),
        (4, 4, 2, 6)
    );
}

#[test]
fn sphere_closed_rule() {
    let vm = check_mesh(
        "uv_sphere",
        load("uv_sphere.obj"),
        &standard_lights(),
        40,
        50,
    );
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn torus_closed_rule_counts_both_tubes() {
    let mut lights = standard_lights();
    lights.push(point(0.0, 0.02, 0.0)); // in the hole, surrounded by the tube
    let vm = check_mesh("torus", load("torus.obj"), &lights, 40, 50);
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn two_sided_triangle_is_closed_and_counts_one() {
    let mut m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
    };
    m.indices.extend([0, 1, 2]);
    let vm = check_mesh("two-sided triangle", &m, &standard_lights()[..2], 30, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
}
