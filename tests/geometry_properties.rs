//! Properties of mesh adjacency and shadow-volume extraction over random meshes
//! (proptest): random closed meshes have closed adjacency, whatever their vertex
//! splitting, corner rotation and triangle order; their silhouettes are closed loops; the
//! volume of any mesh, closed or open, is a closed surface. D1's planar-shadow matrix puts
//! every point between a light and a plane onto the plane, on the light's ray through it.

use glam::{Mat4, Quat, Vec3};
use proptest::prelude::*;
use senka::geometry::adjacency::Adjacency;
use senka::geometry::planar;
use senka::geometry::volume::{VolumeLight, VolumeMesh};
use senka::geometry::Mesh;
use std::collections::HashMap;

/// A closed, star-shaped sphere: `segments` x `rings` quads (poles shared), each vertex
/// at its own radius, indexed with shared vertices, wound outward.
fn star_sphere(segments: usize, rings: usize, radii: &[f32]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut positions = vec![Vec3::Y * radii[0], Vec3::NEG_Y * radii[1 % radii.len()]];
    let mut k = 2;
    for r in 1..rings {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            let dir = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            positions.push(dir * radii[k % radii.len()]);
            k += 1;
        }
    }
    let ring = |r: usize, s: usize| (2 + (r - 1) * segments + s % segments) as u32;
    let mut tris = Vec::new();
    for s in 0..segments {
        // Caps: the top pole is 0, the bottom pole 1.
        tris.push([0, ring(1, s + 1), ring(1, s)]);
        tris.push([1, ring(rings - 1, s), ring(rings - 1, s + 1)]);
        for r in 1..rings - 1 {
            let (a, b, c, d) = (
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s),
                ring(r + 1, s + 1),
            );
            tris.push([a, b, d]);
            tris.push([a, d, c]);
        }
    }
    (positions, tris)
}

/// A closed torus grid with per-vertex radial noise.
fn noisy_torus(segments: usize, rings: usize, noise: &[f32]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for i in 0..segments {
        let u = std::f32::consts::TAU * i as f32 / segments as f32;
        for j in 0..rings {
            let v = std::f32::consts::TAU * j as f32 / rings as f32;
            let minor = 0.3 * noise[(i * rings + j) % noise.len()];
            let centre = Vec3::new(u.cos(), 0.0, u.sin());
            positions.push(centre * (1.0 + minor * v.cos()) + Vec3::Y * minor * v.sin());
        }
    }
    let at = |i: usize, j: usize| ((i % segments) * rings + j % rings) as u32;
    let mut tris = Vec::new();
    for i in 0..segments {
        for j in 0..rings {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            tris.push([a, c, d]);
            tris.push([a, d, b]);
        }
    }
    (positions, tris)
}

/// How a closed mesh is presented: split into one vertex per corner (as OBJ files with
/// per-face normals arrive), corners rotated, triangles shuffled, and placed in space.
#[derive(Clone, Debug)]
struct Presentation {
    split: bool,
    rotations: Vec<u8>,
    order_seed: u64,
    transform: Mat4,
}

fn present(positions: &[Vec3], tris: &[[u32; 3]], p: &Presentation) -> Mesh {
    let mut tris: Vec<[u32; 3]> = tris
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let r = p.rotations[i % p.rotations.len()] as usize % 3;
            [t[r], t[(r + 1) % 3], t[(r + 2) % 3]]
        })
        .collect();
    // A deterministic shuffle from the seed (xorshift).
    let mut x = p.order_seed | 1;
    for i in (1..tris.len()).rev() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        tris.swap(i, (x % (i as u64 + 1)) as usize);
    }
    let place = |v: Vec3| p.transform.transform_point3(v);
    let (positions, indices): (Vec<Vec3>, Vec<u32>) = if p.split {
        let positions: Vec<Vec3> = tris
            .iter()
            .flatten()
            .map(|&i| place(positions[i as usize]))
            .collect();
        let n = positions.len() as u32;
        (positions, (0..n).collect())
    } else {
        (
            positions.iter().map(|&v| place(v)).collect(),
            tris.iter().flatten().copied().collect(),
        )
    };
    Mesh {
        normals: vec![Vec3::Y; positions.len()],
        positions,
        indices,
        ..Mesh::default()
    }
}

fn closed_shape() -> impl Strategy<Value = (Vec<Vec3>, Vec<[u32; 3]>)> {
    prop_oneof![
        (
            3usize..12,
            2usize..10,
            prop::collection::vec(0.5f32..1.5, 1..64)
        )
            .prop_map(|(s, r, radii)| star_sphere(s, r, &radii)),
        (
            3usize..12,
            3usize..10,
            prop::collection::vec(0.3f32..1.0, 1..64)
        )
            .prop_map(|(s, r, noise)| noisy_torus(s, r, &noise)),
    ]
}

fn presentation() -> impl Strategy<Value = Presentation> {
    (
        any::<bool>(),
        prop::collection::vec(0u8..3, 1..16),
        any::<u64>(),
        prop::array::uniform3(-50.0f32..50.0),
        prop::array::uniform4(-1.0f32..1.0),
        0.01f32..100.0,
    )
        .prop_map(|(split, rotations, order_seed, t, q, scale)| {
            let q = Quat::from_xyzw(q[0], q[1], q[2], q[3] + 1.5).normalize();
            Presentation {
                split,
                rotations,
                order_seed,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::splat(scale),
                    q,
                    Vec3::from_array(t) * scale,
                ),
            }
        })
}

/// A light outside the mesh: a point at 2-10 bounding radii from its centre, or a direction.
fn light(mesh: &Mesh, point: bool, dir: [f32; 3], distance: f32) -> VolumeLight {
    let d = Vec3::from_array(dir);
    let d = if d.length() < 1e-3 {
        Vec3::X
    } else {
        d.normalize()
    };
    if point {
        let b = mesh.bounds();
        let radius = (b.max - b.min).length() * 0.5;
        VolumeLight::Point(b.center() + d * radius * distance)
    } else {
        VolumeLight::Directional(d)
    }
}

/// The directed silhouette edges of a volume: the finite edge `v -> u` of every wall
/// triangle `(v, u, u∞)`.
fn silhouette(indices: &[u32], n: u32) -> Vec<(u32, u32)> {
    indices
        .chunks_exact(3)
        .filter(|t| t[0] < n && t[1] < n && t[2] == t[1] + n)
        .map(|t| (t[0], t[1]))
        .collect()
}

/// Every directed edge of the triangle list as often as its reverse (for a directional
/// light all vertices at infinity are one point).
fn assert_surface_closed(indices: &[u32], n: u32, directional: bool) -> Result<(), TestCaseError> {
    let id = |i: u32| if directional && i >= n { n } else { i };
    let mut balance: HashMap<(u32, u32), i64> = HashMap::new();
    for t in indices.chunks_exact(3) {
        for k in 0..3 {
            let (a, b) = (id(t[k]), id(t[(k + 1) % 3]));
            prop_assert_ne!(a, b, "degenerate volume triangle {:?}", t);
            *balance.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
    }
    let open = balance.values().filter(|&&b| b != 0).count();
    prop_assert_eq!(open, 0, "volume edges not closed");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn adjacency_of_random_closed_meshes_is_closed(
        (positions, tris) in closed_shape(),
        p in presentation(),
    ) {
        let mesh = present(&positions, &tris, &p);
        let adj = Adjacency::new(&mesh);
        let stats = adj.stats();
        prop_assert!(adj.is_closed(), "{}", stats);
        prop_assert_eq!(stats.boundary_edges, 0);
        prop_assert_eq!(stats.unbalanced_edges, 0);
        prop_assert_eq!(stats.welded_vertices, positions.len(), "welding merged or missed vertices");
        prop_assert!(adj.closed_components().iter().all(|&c| c));
        // Euler: E = 3T / 2 on a closed triangle mesh.
        prop_assert_eq!(2 * stats.edges, 3 * tris.len());

        // Taking one triangle away opens it.
        let mut open = mesh.clone();
        let drop = (p.order_seed % (open.indices.len() as u64 / 3)) as usize;
        open.indices.drain(3 * drop..3 * drop + 3);
        let stats = Adjacency::new(&open).stats();
        prop_assert!(!stats.is_closed());
        prop_assert_eq!(stats.boundary_edges, 3);
    }

    #[test]
    fn silhouette_loops_of_closed_meshes_are_closed(
        (positions, tris) in closed_shape(),
        p in presentation(),
        point in any::<bool>(),
        dir in prop::array::uniform3(-1.0f32..1.0),
        distance in 2.0f32..10.0,
    ) {
        let mesh = present(&positions, &tris, &p);
        let vm = VolumeMesh::new(&mesh);
        let n = vm.welded_vertex_count();
        let l = light(&mesh, point, dir, distance);
        let mut out = Vec::new();
        let stats = vm.extract(l, &mut out);
        let edges = silhouette(&out, n);
        prop_assert!(!edges.is_empty(), "a closed mesh lit from outside has a silhouette");
        prop_assert_eq!(edges.len(), stats.wall_quads);
        // Closed loops: at every vertex as many silhouette edges leave as arrive.
        let mut degree: HashMap<u32, i64> = HashMap::new();
        for &(a, b) in &edges {
            *degree.entry(a).or_default() += 1;
            *degree.entry(b).or_default() -= 1;
        }
        prop_assert!(degree.values().all(|&d| d == 0), "open silhouette: {:?}", degree);
        assert_surface_closed(&out, n, !point)?;
    }

    #[test]
    fn volumes_of_open_meshes_are_closed_surfaces(
        (positions, tris) in closed_shape(),
        p in presentation(),
        holes in prop::collection::vec(any::<u16>(), 1..6),
        point in any::<bool>(),
        dir in prop::array::uniform3(-1.0f32..1.0),
        distance in 2.0f32..10.0,
    ) {
        let mut mesh = present(&positions, &tris, &p);
        for h in holes {
            let t = mesh.indices.len() / 3;
            if t > 1 {
                let k = h as usize % t;
                mesh.indices.drain(3 * k..3 * k + 3);
            }
        }
        let vm = VolumeMesh::new(&mesh);
        let mut out = Vec::new();
        vm.extract(light(&mesh, point, dir, distance), &mut out);
        prop_assert!(!out.is_empty());
        assert_surface_closed(&out, vm.welded_vertex_count(), !point)?;
    }
}

/// A random plane `(n k, d k)`: unit normal `n` from a random direction, offset `d`, and a
/// scale `k` (D1 takes any non-zero multiple of the plane's coefficients).
fn plane_strategy() -> impl Strategy<Value = (Vec3, f32, f32)> {
    (
        prop::array::uniform3(-1.0f32..1.0),
        -5.0f32..5.0,
        prop_oneof![0.2f32..4.0, -4.0f32..-0.2],
    )
        .prop_filter("a direction", |(v, _, _)| Vec3::from(*v).length() > 0.1)
        .prop_map(|(v, d, k)| (Vec3::from(v).normalize(), d, k))
}

/// Two unit vectors spanning the plane with normal `n`.
fn tangents(n: Vec3) -> (Vec3, Vec3) {
    let a = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let t = n.cross(a).normalize();
    (t, n.cross(t))
}

/// |p . (y, 1)| within a relative epsilon of the terms' size (f32 rounding of each term).
fn on_plane(plane: glam::Vec4, y: Vec3) -> Result<(), TestCaseError> {
    let value = plane.dot(y.extend(1.0));
    let size = (plane.truncate().abs() * y.abs()).element_sum() + plane.w.abs();
    prop_assert!(
        value.abs() <= 1e-4 * size.max(1e-3),
        "plane value {value} at {y} (terms of size {size})"
    );
    Ok(())
}

/// `a` and `b` parallel within a relative epsilon (their cross product against their lengths).
fn parallel(a: Vec3, b: Vec3) -> bool {
    a.cross(b).length() <= 1e-4 * a.length() * b.length() + 1e-6
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// A point light at height h above the plane and a point strictly between the plane and
    /// the light's height (a fraction s of it, never at the light): the shadow lies on the
    /// plane and on the ray from the light through the point, beyond the point.
    #[test]
    fn planar_shadows_of_a_point_light_lie_on_the_plane_and_the_ray(
        (n, d, k) in plane_strategy(),
        light_uv in prop::array::uniform2(-5.0f32..5.0),
        point_uv in prop::array::uniform2(-5.0f32..5.0),
        h in 0.5f32..20.0,
        s in 0.02f32..0.9,
    ) {
        let (t1, t2) = tangents(n);
        let on = |uv: [f32; 2]| -d * n + uv[0] * t1 + uv[1] * t2;
        let light = on(light_uv) + h * n;
        let point = on(point_uv) + s * h * n;
        let plane = (n * k).extend(d * k);
        let m = planar::shadow_matrix(plane, planar::point_light(light));
        let y = planar::project(&m, point);
        on_plane(plane, y)?;
        let (to_point, to_shadow) = (point - light, y - light);
        prop_assert!(parallel(to_point, to_shadow), "{y} is off the ray from {light} through {point}");
        prop_assert!(to_point.dot(to_shadow) > 0.0, "the shadow is on the point's side of the light");
        prop_assert!(to_shadow.length() >= to_point.length() * (1.0 - 1e-4), "the shadow is beyond the point");
    }

    /// A directional light travelling toward the plane (not grazing it) and a point above
    /// the plane: the shadow lies on the plane, and is the point moved along the travel
    /// direction.
    #[test]
    fn planar_shadows_of_a_directional_light_lie_on_the_plane_along_the_direction(
        (n, d, k) in plane_strategy(),
        lateral in prop::array::uniform2(-1.0f32..1.0),
        steepness in 0.15f32..1.0,
        point_uv in prop::array::uniform2(-5.0f32..5.0),
        height in 0.05f32..10.0,
    ) {
        let (t1, t2) = tangents(n);
        let travel = (-steepness * n + lateral[0] * t1 + lateral[1] * t2).normalize();
        let point = -d * n + point_uv[0] * t1 + point_uv[1] * t2 + height * n;
        let plane = (n * k).extend(d * k);
        let m = planar::shadow_matrix(plane, planar::directional_light(travel));
        let y = planar::project(&m, point);
        on_plane(plane, y)?;
        let moved = y - point;
        prop_assert!(parallel(moved, travel), "{y} is not {point} moved along {travel}");
        prop_assert!(moved.dot(travel) > 0.0, "the shadow is downstream of the point");
    }
}
