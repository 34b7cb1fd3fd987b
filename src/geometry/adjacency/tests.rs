use super::test_meshes::{cube_with_doubled_face, cube_with_fin, load, two_sided_plane};
use super::*;
use crate::geometry::primitives;
use std::collections::HashMap;

#[test]
fn weld_merges_across_cell_boundaries_and_keeps_distinct_points() {
    let eps = 0.01;
    // 0.0199 and 0.0201 straddle a cell boundary (cells are 0.02 wide).
    let p = [
        Vec3::new(0.0199, 0.0, 0.0),
        Vec3::new(0.0201, 0.0, 0.0),
        Vec3::new(0.05, 0.0, 0.0),
        Vec3::new(0.0199, 0.0, 0.0),
    ];
    let (w, remap) = weld(&p, eps);
    assert_eq!(w.len(), 2);
    assert_eq!(remap, vec![0, 0, 1, 0]);
    let (w, remap) = weld(&p, 0.0);
    assert_eq!((w.len(), remap), (3, vec![0, 1, 2, 0]));
}

#[test]
fn cube_with_split_normals_welds_closed() {
    let cube = primitives::cube();
    assert_eq!(cube.positions.len(), 24);
    let s = Adjacency::new(&cube).stats();
    assert_eq!(
        (s.triangles, s.welded_vertices, s.edges, s.manifold_edges),
        (12, 8, 18, 18)
    );
    assert!(s.is_closed(), "{s}");
}

#[test]
fn flipped_face_and_degenerate_triangles_are_reported() {
    let mut cube = primitives::cube();
    cube.indices.swap(0, 1); // flip one triangle of the first face
    let s = Adjacency::new(&cube).stats();
    // The flipped triangle's three edges now run the same way as their neighbours'.
    assert_eq!((s.inconsistent_edges, s.manifold_edges), (3, 15));
    assert_eq!(s.unbalanced_edges, 3);
    assert!(!s.is_closed() && !s.is_manifold());

    let mut cube = primitives::cube();
    let v = cube.indices[0];
    let w = cube.indices[1];
    cube.indices.extend([v, w, v]); // a -> b -> a: degenerate, its edges cancel
    cube.positions
        .push(cube.positions[w as usize] + Vec3::splat(1e-9)); // welds onto w
    let extra = cube.positions.len() as u32 - 1;
    cube.indices.extend([v, w, extra]);
    let a = Adjacency::new(&cube);
    let s = a.stats();
    assert_eq!((s.triangles, s.degenerate_triangles, s.edges), (14, 2, 18));
    assert!(
        s.is_closed(),
        "degenerate triangles must not open the cube: {s}"
    );
    assert!(a.is_degenerate(12) && a.is_degenerate(13));
}

#[test]
fn zero_area_sliver_keeps_a_t_junction_closed() {
    // A tetrahedron whose edge 0-1 is split by vertex 4 on one side only, and the
    // zero-area sliver (0, 4, 1) closes the T-junction.
    let p = [
        Vec3::ZERO,
        Vec3::X,
        Vec3::Y,
        Vec3::Z,
        Vec3::new(0.5, 0.0, 0.0),
    ];
    // Faces of the tetrahedron (outward): (0,2,1), (0,1,3), (1,2,3), (0,3,2).
    // Split (0,1,3) into (0,4,3), (4,1,3); the sliver (0,1,4) pairs the other side.
    let idx = [0, 2, 1, 0, 4, 3, 4, 1, 3, 1, 2, 3, 0, 3, 2, 0, 1, 4];
    let a = Adjacency::from_indexed(&p, &idx, 1e-6);
    let s = a.stats();
    assert_eq!((s.zero_area_triangles, s.degenerate_triangles), (1, 0));
    assert!(s.is_closed() && s.is_manifold(), "{s}");
    assert!(a.closed_components().iter().all(|&c| c));
}

#[test]
fn balanced_non_manifold_meshes_are_closed() {
    let a = Adjacency::new(&two_sided_plane());
    let s = a.stats();
    assert_eq!(
        (
            s.edges,
            s.manifold_edges,
            s.non_manifold_edges,
            s.unbalanced_edges
        ),
        (5, 4, 1, 0),
        "{s}"
    );
    assert!(s.is_closed() && !s.is_manifold(), "{s}");
    assert!(a.closed_components().iter().all(|&c| c));

    let a = Adjacency::new(&cube_with_fin());
    let s = a.stats();
    // The cube edge under the fin and the fin's diagonal carry four triangles each.
    assert_eq!(
        (
            s.edges,
            s.non_manifold_edges,
            s.boundary_edges,
            s.unbalanced_edges
        ),
        (18 + 4, 2, 0, 0),
        "{s}"
    );
    assert!(s.is_closed() && !s.is_manifold(), "{s}");
    assert!(a.closed_components().iter().all(|&c| c));

    // The same structure with one winding repeated instead: unbalanced, not closed.
    let a = Adjacency::new(&cube_with_doubled_face());
    let s = a.stats();
    assert_eq!(
        (s.boundary_edges, s.non_manifold_edges, s.unbalanced_edges),
        (0, 5, 4),
        "{s}"
    );
    assert!(!s.is_closed(), "{s}");
    assert!(a.closed_components().iter().all(|&c| !c));
}

/// `closed_components` recomputed from the triangles alone, without the edge map:
/// components by flood fill over shared undirected edges, closed when every edge of
/// the component is run as often in each direction.
fn closed_by_directed_edges(a: &Adjacency) -> Vec<bool> {
    let tris = a.triangles();
    let live = |t: usize| !a.is_degenerate(t);
    let key = |x: u32, y: u32| (x.min(y), x.max(y));
    let mut net: HashMap<(u32, u32), i32> = HashMap::new();
    let mut users: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in tris.iter().enumerate().filter(|&(t, _)| live(t)) {
        for k in 0..3 {
            let (x, y) = (tri[k], tri[(k + 1) % 3]);
            *net.entry(key(x, y)).or_default() += if x < y { 1 } else { -1 };
            users.entry(key(x, y)).or_default().push(t);
        }
    }
    let mut closed = vec![false; tris.len()];
    let mut seen = vec![false; tris.len()];
    for start in (0..tris.len()).filter(|&t| live(t)) {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let (mut stack, mut component, mut balanced) = (vec![start], Vec::new(), true);
        while let Some(t) = stack.pop() {
            component.push(t);
            for k in 0..3 {
                let e = key(tris[t][k], tris[t][(k + 1) % 3]);
                balanced &= net[&e] == 0;
                for &u in &users[&e] {
                    if !seen[u] {
                        seen[u] = true;
                        stack.push(u);
                    }
                }
            }
        }
        for t in component {
            closed[t] = balanced;
        }
    }
    closed
}

#[test]
fn closed_components_agree_with_a_count_of_directed_edges() {
    let mut mixed = cube_with_fin();
    let mut sheet = primitives::plane(glam::Vec2::splat(1.0));
    for p in &mut sheet.positions {
        p.y -= 2.0;
    }
    mixed.append(&sheet);
    mixed.append(&cube_with_doubled_face());
    let built = [
        two_sided_plane(),
        cube_with_fin(),
        cube_with_doubled_face(),
        mixed,
    ];
    let loaded = [
        "torus.obj",
        "utah_teapot_bezier.obj",
        "stanford_bunny.obj",
        "stanford_dragon_vrip_res4.obj",
        "stanford_dragon_vrip_res3.obj",
        "stanford_dragon_vrip_res2.obj",
    ]
    .map(load);
    for (k, m) in built.iter().chain(loaded).enumerate() {
        let a = Adjacency::new(m);
        let closed = a.closed_components();
        assert_eq!(closed, closed_by_directed_edges(&a), "mesh {k}");
        let all = (0..closed.len()).all(|t| a.is_degenerate(t) || closed[t]);
        assert_eq!(all, a.is_closed(), "mesh {k}");
    }
}

#[test]
fn closed_components_are_found_per_part() {
    let mut m = primitives::cube();
    let mut plane = primitives::plane(glam::Vec2::splat(1.0));
    for p in &mut plane.positions {
        p.y -= 2.0;
    }
    m.append(&plane);
    let a = Adjacency::new(&m);
    assert!(!a.is_closed());
    let closed = a.closed_components();
    assert!(closed[..12].iter().all(|&c| c));
    assert!(closed[12..].iter().all(|&c| !c));
}

fn stats_of(name: &str) -> (Adjacency, EdgeStats) {
    let a = Adjacency::new(load(name));
    let s = a.stats();
    println!("{name}: {s}");
    (a, s)
}

#[test]
fn real_meshes_have_the_documented_edge_structure() {
    for name in ["uv_sphere.obj", "torus.obj"] {
        let (_, s) = stats_of(name);
        assert!(s.is_closed(), "{name}: {s}");
        assert_eq!(s.degenerate_triangles, 0);
    }
    let (_, s) = stats_of("utah_teapot_bezier.obj");
    assert_eq!(s.boundary_edges, 192, "{s}");
    let (_, s) = stats_of("stanford_bunny.obj");
    assert_eq!(s.boundary_edges, 223, "{s}");
    // The dragons: no boundary, non-manifold edges, but every edge balanced (a closed
    // oriented surface, so the closed volume rule applies).
    for name in [
        "stanford_dragon_vrip_res4.obj",
        "stanford_dragon_vrip_res3.obj",
        "stanford_dragon_vrip_res2.obj",
    ] {
        let (a, s) = stats_of(name);
        assert!(s.non_manifold_edges > 0, "{name}: {s}");
        assert_eq!(
            (s.boundary_edges, s.unbalanced_edges),
            (0, 0),
            "{name}: {s}"
        );
        assert!(s.is_closed() && !s.is_manifold(), "{name}: {s}");
        let closed = a.closed_components();
        assert!(
            (0..closed.len()).all(|t| a.is_degenerate(t) || closed[t]),
            "{name}: a component is not closed"
        );
    }
}

#[test]
fn dragon_res2_is_non_manifold_as_documented() {
    let (a, s) = stats_of("stanford_dragon_vrip_res2.obj");
    let mut histogram = [0usize; 10];
    for e in 0..a.edge_count() {
        histogram[a.edge_uses(e).len().min(9)] += 1;
    }
    println!("dragon res2 edges by triangle count (0..=9+): {histogram:?}");
    let four_to_eight: usize = histogram[4..=8].iter().sum();
    assert_eq!(s.non_manifold_edges, histogram[3..].iter().sum::<usize>());
    assert_eq!(four_to_eight, 2_534, "edges with 4-8 triangles");
    // Triangles on the same three welded vertices, per winding.
    let mut by_set: HashMap<[u32; 3], (usize, usize)> = HashMap::new();
    for (t, tri) in a.triangles().iter().enumerate() {
        if a.is_degenerate(t) {
            continue;
        }
        let mut key = *tri;
        key.sort_unstable();
        let r = (0..3).min_by_key(|&k| tri[k]).unwrap();
        let e = by_set.entry(key).or_default();
        if tri[(r + 1) % 3] == key[1] {
            e.0 += 1;
        } else {
            e.1 += 1;
        }
    }
    let both_windings = by_set.values().filter(|(p, m)| *p > 0 && *m > 0).count();
    let same_winding = by_set.values().filter(|(p, m)| *p > 1 || *m > 1).count();
    println!("dragon res2: {both_windings} vertex sets carry both windings, {same_winding} a repeated winding");
    assert_eq!(both_windings, 1_403);
}
