//! Closed meshes (every edge balanced, manifold or not): the closed rule counts the
//! away-facing triangles crossed, 1 behind a convex piece or a two-sided sheet.

use super::check::check_mesh;
use super::*;
use crate::geometry::adjacency::test_meshes::{cube_with_fin, load, two_sided_plane};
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
        ..Mesh::default()
    };
    m.indices.extend([0, 1, 2]);
    let vm = check_mesh("two-sided triangle", &m, &standard_lights()[..2], 30, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn two_sided_plane_is_non_manifold_closed_and_counts_one() {
    let m = two_sided_plane();
    let mut lights = standard_lights()[..3].to_vec();
    lights.push(directional(0.6, -1.0, 0.35));
    let vm = check_mesh("two-sided plane", &m, &lights, 30, 40);
    assert_eq!(vm.rule(), VolumeRule::Closed);
    assert_eq!(vm.edge_stats().non_manifold_edges, 1);
    // From either side one triangle of each pair faces away: 2 caps per triangle for a
    // point light, the 4 outer edges as walls, the diagonal none (its away-facing uses
    // run it both ways).
    let mut out = Vec::new();
    for y in [3.0, -3.0] {
        let s = vm.extract(VolumeLight::Point(Vec3::new(0.1, y, 0.2)), &mut out);
        assert_eq!(
            (
                s.silhouette_edges,
                s.wall_quads,
                s.cap_triangles,
                s.volume_triangles
            ),
            (4, 4, 4, 12)
        );
    }
    // Exactly edge-on: nothing faces away, nothing is emitted.
    let s = vm.extract(VolumeLight::Point(Vec3::new(3.0, 0.0, 0.5)), &mut out);
    assert_eq!((s, out.len()), (ExtractStats::default(), 0));
}

#[test]
fn cube_with_a_two_sided_fin_is_closed_and_counts_one_behind_the_fin() {
    let m = cube_with_fin();
    let mut lights = standard_lights();
    // In the fin's plane x = y (the frame keeps it: the bounds are symmetric in x, y):
    // both fin triangles exactly edge-on.
    lights.push(point(0.9, 0.9, 0.2));
    lights.push(directional(0.5, 0.5, -0.7));
    lights.push(directional(-0.3, -1.0, 0.2));
    let vm = check_mesh("cube with a fin", &m, &lights, 40, 50);
    assert_eq!(vm.rule(), VolumeRule::Closed);
    assert_eq!(vm.edge_stats().non_manifold_edges, 2);

    let cube = VolumeMesh::new(&primitives::cube());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    // Edge-on fin: exactly the cube's volume.
    for l in [
        VolumeLight::Point(Vec3::new(2.0, 2.0, 0.3)),
        VolumeLight::Directional(Vec3::new(0.5, 0.5, -0.7)),
    ] {
        assert_eq!(vm.extract(l, &mut a), cube.extract(l, &mut b), "{l:?}");
    }
    // Light straight above: the cube's side faces are edge-on, its bottom and the fin's
    // lower side face away. Walls: the cube's 4 bottom edges, the fin's 3 outer edges
    // and the cube edge under the fin (top face and upper fin side lit, the cube's
    // side edge-on, the lower fin side away: m = ±1); the fin's diagonal none (its two
    // away-facing uses run it both ways).
    let s = vm.extract(VolumeLight::Directional(Vec3::NEG_Y), &mut a);
    assert_eq!(
        (
            s.silhouette_edges,
            s.wall_quads,
            s.cap_triangles,
            s.volume_triangles
        ),
        (8, 8, 4, 12)
    );
}

/// A triangle and its duplicate of opposite winding get bitwise opposite planes, so one
/// of them faces away from any light not exactly in their plane, however close.
#[test]
fn duplicate_pairs_of_opposite_winding_always_split_one_away() {
    let mut rng = Rng::new(99);
    for (name, mesh) in [
        ("two-sided plane", two_sided_plane()),
        ("cube with a fin", cube_with_fin()),
        ("dragon res2", load("stanford_dragon_vrip_res2.obj").clone()),
    ] {
        let vm = VolumeMesh::new(&mesh);
        let mut by_corners: std::collections::HashMap<[u32; 3], Vec<usize>> = Default::default();
        for (t, tri) in vm.tris.iter().enumerate() {
            if vm.plane_x[t] != 0.0 || vm.plane_y[t] != 0.0 || vm.plane_z[t] != 0.0 {
                let mut key = *tri;
                key.sort_unstable();
                by_corners.entry(key).or_default().push(t);
            }
        }
        let opposite = |t: usize, u: usize| {
            let r = (0..3).find(|&k| vm.tris[u][k] == vm.tris[t][0]).unwrap();
            vm.tris[u][(r + 1) % 3] == vm.tris[t][2]
        };
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for group in by_corners.values() {
            for (i, &t) in group.iter().enumerate() {
                for &u in &group[i + 1..] {
                    if opposite(t, u) {
                        pairs.push((t, u));
                    }
                }
            }
        }
        pairs.sort_unstable();
        assert!(!pairs.is_empty(), "{name}");
        for &(t, u) in &pairs {
            let planes = [&vm.plane_x, &vm.plane_y, &vm.plane_z, &vm.plane_w];
            for p in planes {
                // Exactly opposite (0 and -0 alike: both give d = 0).
                assert_eq!(p[t], -p[u], "{name}: {t} {u}");
            }
        }
        // Lights a hair off the planes of some pairs (and in them, up to rounding).
        let mut facing = Vec::new();
        let (mut edge_on, mut checked) = (0, 0);
        let step = pairs.len().div_ceil(150);
        for &(t, _) in pairs.iter().step_by(step) {
            let n = Vec3::new(vm.plane_x[t], vm.plane_y[t], vm.plane_z[t]);
            let [a, b, c] = vm.tris[t].map(|i| {
                let v = vm.vertices()[i as usize];
                Vec3::new(v[0], v[1], v[2])
            });
            let centroid = (a + b + c) / 3.0;
            let along = (b - a).normalize() * vm.bounds().diagonal();
            for k in 0..4 {
                let off = (rng.range(-1.0, 1.0) * 10f64.powi(-k - 5)) as f32;
                for light in [
                    VolumeLight::Point(centroid + along * (k as f32 + 0.5) + n * off),
                    VolumeLight::Directional(-(along + n * off * along.length())),
                ] {
                    vm.classify(light, &mut facing);
                    for &(t, u) in &pairs {
                        let (ft, fu) = (facing[t], facing[u]);
                        assert!(
                            ft + fu == -1 || (ft, fu) == (0, 0),
                            "{name}: pair ({t}, {u}) classified ({ft}, {fu}) for {light:?}"
                        );
                        edge_on += ((ft, fu) == (0, 0)) as usize;
                        checked += 1;
                    }
                }
            }
        }
        println!(
            "{name}: {} duplicate pairs, {checked} pair classifications, {edge_on} exactly edge-on",
            pairs.len()
        );
    }
}

#[test]
fn dragon_res4_closed_rule() {
    let mut lights = standard_lights();
    lights.push(directional(-0.2, 0.3, -1.0));
    let vm = check_mesh(
        "dragon res4",
        load("stanford_dragon_vrip_res4.obj"),
        &lights,
        40,
        60,
    );
    assert_eq!(vm.rule(), VolumeRule::Closed);
    assert!(!vm.edge_stats().is_manifold());
}

#[test]
fn dragon_res3_closed_rule() {
    let lights = [point(-0.55, 0.1, 0.45), directional(0.0, -1.0, 0.0)];
    let vm = check_mesh(
        "dragon res3",
        load("stanford_dragon_vrip_res3.obj"),
        &lights,
        30,
        60,
    );
    assert_eq!(vm.rule(), VolumeRule::Closed);
}

#[test]
fn dragon_res2_closed_rule() {
    let lights = [
        point(0.05, 1.2, 0.1),
        point(0.9, 0.5, -0.6),
        directional(0.6, -1.0, 0.35),
        directional(-0.2, 0.3, -1.0),
    ];
    let vm = check_mesh(
        "dragon res2",
        load("stanford_dragon_vrip_res2.obj"),
        &lights,
        40,
        60,
    );
    assert_eq!(vm.rule(), VolumeRule::Closed);
    assert!(!vm.edge_stats().is_manifold());
}
