//! Mesh adjacency for shadow volumes (D3): welding of coincident positions, then an
//! edge map built once per mesh.
//!
//! Meshes arrive with one vertex per (position, normal, uv) combination, so a closed
//! cube has 24 vertices and every crease looks like a boundary. [`weld`] merges
//! positions closer than [`WELD_EPSILON`] times the bounding-box diagonal; the edge map
//! then lists, for every undirected welded edge, the triangles that use it and in which
//! direction. From the number of uses and their directions each edge is
//!
//! - a *boundary* edge (1 triangle),
//! - a *manifold* edge (2 triangles running it in opposite directions),
//! - an *inconsistent* edge (2 triangles running it in the same direction: the
//!   orientation flips across it),
//! - a *non-manifold* edge (3 or more triangles).
//!
//! Triangles with two equal welded corners are *degenerate*: they are left out of the
//! edge map (their edges cancel: `a->b` and `b->a`). Triangles with three distinct
//! corners but zero area (collinear corners) stay in the map, so a sliver that fills a
//! T-junction does not open a closed mesh; they are counted in
//! [`EdgeStats::zero_area_triangles`] and cast nothing.

use super::Mesh;
use crate::config::WELD_EPSILON;
use glam::Vec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Counts describing a mesh's welded edge structure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EdgeStats {
    /// Triangles of the input mesh (degenerate ones included).
    pub triangles: usize,
    /// Distinct positions after welding.
    pub welded_vertices: usize,
    /// Undirected welded edges of the non-degenerate triangles.
    pub edges: usize,
    /// Edges used by exactly one triangle.
    pub boundary_edges: usize,
    /// Edges used by exactly two triangles in opposite directions.
    pub manifold_edges: usize,
    /// Edges used by exactly two triangles in the same direction.
    pub inconsistent_edges: usize,
    /// Edges used by three or more triangles.
    pub non_manifold_edges: usize,
    /// Triangles with two equal welded corners (dropped from the edge map).
    pub degenerate_triangles: usize,
    /// Triangles with three distinct welded corners but a zero cross product (kept in
    /// the edge map, never cast).
    pub zero_area_triangles: usize,
}

impl EdgeStats {
    /// True when every edge is a manifold edge (exactly two triangles, opposite
    /// directions) and there is at least one edge. Degenerate triangles do not matter:
    /// they are not part of the edge map. A closed mesh in this sense is the boundary of
    /// a solid (possibly several, possibly inside out), which is what the classic
    /// silhouette volume needs.
    pub fn is_closed(&self) -> bool {
        self.edges > 0
            && self.boundary_edges == 0
            && self.inconsistent_edges == 0
            && self.non_manifold_edges == 0
    }
}

impl std::fmt::Display for EdgeStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} triangles, {} welded vertices, {} edges: {} manifold, {} boundary, {} inconsistent, {} non-manifold; \
             {} degenerate and {} zero-area triangles; {}",
            self.triangles,
            self.welded_vertices,
            self.edges,
            self.manifold_edges,
            self.boundary_edges,
            self.inconsistent_edges,
            self.non_manifold_edges,
            self.degenerate_triangles,
            self.zero_area_triangles,
            if self.is_closed() { "closed" } else { "not closed" }
        )
    }
}

/// What the uses of one edge make it (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    Boundary,
    Manifold,
    Inconsistent,
    NonManifold,
}

/// One use of an undirected edge `[v0, v1]` (`v0 < v1`) by a triangle: `sign` is +1
/// when the triangle's winding runs `v0 -> v1`, -1 when it runs `v1 -> v0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeUse {
    pub triangle: u32,
    pub sign: i8,
}

/// Multiplicative hasher for the weld grid's integer cell keys (the std SipHash is
/// several times slower and buys nothing here: the keys are not attacker controlled).
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// Welds positions closer than `epsilon` (absolute, Euclidean) together. Returns the
/// welded positions (each the first input position of its group) and, per input
/// position, the index of its welded position.
///
/// The positions are hashed into a grid of cells of size `2 * epsilon`; a position is
/// compared with the representatives in the 2 x 2 x 2 cells its epsilon-ball touches,
/// so two positions within epsilon always meet, whatever cell boundary lies between
/// them. Grouping is greedy in input order (a chain of points each just under epsilon
/// apart is not merged transitively). With `epsilon <= 0` only identical positions merge.
pub fn weld(positions: &[Vec3], epsilon: f32) -> (Vec<Vec3>, Vec<u32>) {
    let mut welded: Vec<Vec3> = Vec::new();
    let mut remap = Vec::with_capacity(positions.len());
    if epsilon.is_nan() || epsilon <= 0.0 || epsilon.is_infinite() {
        let mut seen: HashMap<[u32; 3], u32, BuildHasherDefault<CellHasher>> = HashMap::default();
        for p in positions {
            let key = p.to_array().map(|c| (c + 0.0).to_bits()); // +0.0 folds -0 into 0
            let i = *seen.entry(key).or_insert_with(|| {
                welded.push(*p);
                welded.len() as u32 - 1
            });
            remap.push(i);
        }
        return (welded, remap);
    }
    let origin = positions
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |m, p| m.min(*p));
    let cell = 2.0 * epsilon;
    let eps2 = epsilon * epsilon;
    // Cell -> first representative in it; `next` chains representatives of one cell.
    let mut heads: HashMap<[i32; 3], u32, BuildHasherDefault<CellHasher>> = HashMap::default();
    heads.reserve(positions.len());
    let mut next: Vec<u32> = Vec::new();
    let coord = |x: f32| (x / cell).floor() as i32; // saturating cast: NaN -> 0
    for &p in positions {
        let q = p - origin;
        let lo = (q - epsilon).to_array().map(coord);
        let hi = (q + epsilon).to_array().map(coord);
        let mut found = u32::MAX;
        'search: for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    let mut r = heads.get(&[x, y, z]).copied().unwrap_or(u32::MAX);
                    while r != u32::MAX {
                        if welded[r as usize].distance_squared(p) <= eps2 {
                            found = r;
                            break 'search;
                        }
                        r = next[r as usize];
                    }
                }
            }
        }
        if found == u32::MAX {
            found = welded.len() as u32;
            welded.push(p);
            let key = q.to_array().map(coord);
            next.push(heads.insert(key, found).unwrap_or(u32::MAX));
        }
        remap.push(found);
    }
    (welded, remap)
}

/// Welded positions, welded triangles and the edge map of one mesh.
///
/// Edges are stored in compressed rows: edge `e` is `edges[e] = [v0, v1]` with
/// `v0 < v1`, and its uses are `uses[use_start[e]..use_start[e + 1]]`, sorted by
/// triangle.
#[derive(Clone, Debug)]
pub struct Adjacency {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    degenerate: Vec<bool>,
    zero_area: Vec<bool>,
    edges: Vec<[u32; 2]>,
    use_start: Vec<u32>,
    uses: Vec<EdgeUse>,
    stats: EdgeStats,
}

impl Adjacency {
    /// Welds `mesh` with [`WELD_EPSILON`] times its bounding-box diagonal and builds the
    /// edge map.
    pub fn new(mesh: &Mesh) -> Adjacency {
        Adjacency::from_indexed(
            &mesh.positions,
            &mesh.indices,
            WELD_EPSILON * mesh.bounds().diagonal(),
        )
    }

    /// Same as [`Adjacency::new`] from raw arrays and an absolute weld distance.
    /// Indices out of range make the triangle degenerate instead of panicking.
    pub fn from_indexed(positions: &[Vec3], indices: &[u32], weld_epsilon: f32) -> Adjacency {
        let (welded, remap) = weld(positions, weld_epsilon);
        let n = remap.len();
        let triangles: Vec<[u32; 3]> = indices
            .chunks_exact(3)
            .map(|c| {
                [c[0], c[1], c[2]].map(|i| {
                    if (i as usize) < n {
                        remap[i as usize]
                    } else {
                        u32::MAX
                    }
                })
            })
            .collect();
        let degenerate: Vec<bool> = triangles
            .iter()
            .map(|&[a, b, c]| {
                a == b || b == c || c == a || a == u32::MAX || b == u32::MAX || c == u32::MAX
            })
            .collect();
        let zero_area: Vec<bool> = triangles
            .iter()
            .zip(&degenerate)
            .map(|(t, &d)| {
                !d && {
                    let [a, b, c] = t.map(|i| welded[i as usize]);
                    (b - a).cross(c - a) == Vec3::ZERO
                }
            })
            .collect();

        // Half-edges keyed by the undirected edge, sorted: runs of equal keys are edges.
        let mut half: Vec<(u64, u32)> = Vec::with_capacity(3 * triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            if degenerate[t] {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let key = ((a.min(b) as u64) << 32) | a.max(b) as u64;
                half.push((key, ((t as u32) << 1) | (a > b) as u32));
            }
        }
        half.sort_unstable();

        let mut edges = Vec::new();
        let mut use_start = vec![0u32];
        let mut uses = Vec::with_capacity(half.len());
        let mut stats = EdgeStats {
            triangles: triangles.len(),
            welded_vertices: welded.len(),
            degenerate_triangles: degenerate.iter().filter(|&&d| d).count(),
            zero_area_triangles: zero_area.iter().filter(|&&z| z).count(),
            ..EdgeStats::default()
        };
        let mut i = 0;
        while i < half.len() {
            let key = half[i].0;
            let mut j = i;
            while j < half.len() && half[j].0 == key {
                let v = half[j].1;
                uses.push(EdgeUse {
                    triangle: v >> 1,
                    sign: if v & 1 == 0 { 1 } else { -1 },
                });
                j += 1;
            }
            edges.push([(key >> 32) as u32, key as u32]);
            use_start.push(uses.len() as u32);
            match kind_of(&uses[i..j]) {
                EdgeKind::Boundary => stats.boundary_edges += 1,
                EdgeKind::Manifold => stats.manifold_edges += 1,
                EdgeKind::Inconsistent => stats.inconsistent_edges += 1,
                EdgeKind::NonManifold => stats.non_manifold_edges += 1,
            }
            i = j;
        }
        stats.edges = edges.len();
        Adjacency {
            positions: welded,
            triangles,
            degenerate,
            zero_area,
            edges,
            use_start,
            uses,
            stats,
        }
    }

    pub fn stats(&self) -> EdgeStats {
        self.stats
    }

    pub fn is_closed(&self) -> bool {
        self.stats.is_closed()
    }

    /// The welded positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Every input triangle with welded corner indices (degenerate ones included; an
    /// out-of-range input index reads `u32::MAX`).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// True for triangles left out of the edge map (two equal welded corners).
    pub fn is_degenerate(&self, t: usize) -> bool {
        self.degenerate[t]
    }

    /// True for triangles with three distinct corners and zero area.
    pub fn is_zero_area(&self, t: usize) -> bool {
        self.zero_area[t]
    }

    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Welded corners `[v0, v1]` of edge `e`, `v0 < v1`.
    pub fn edge(&self, e: usize) -> [u32; 2] {
        self.edges[e]
    }

    /// The triangles using edge `e`, with their direction along `[v0, v1]`.
    pub fn edge_uses(&self, e: usize) -> &[EdgeUse] {
        &self.uses[self.use_start[e] as usize..self.use_start[e + 1] as usize]
    }

    pub fn edge_kind(&self, e: usize) -> EdgeKind {
        kind_of(self.edge_uses(e))
    }

    /// Per triangle: whether its connected component (triangles joined through shared
    /// edges of any kind) has manifold edges only, i.e. is a closed surface on its own.
    /// Degenerate triangles read `false`.
    pub fn closed_components(&self) -> Vec<bool> {
        let mut parent: Vec<u32> = (0..self.triangles.len() as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                let up = parent[parent[x as usize] as usize];
                parent[x as usize] = up;
                x = up;
            }
            x
        }
        for e in 0..self.edges.len() {
            let uses = self.edge_uses(e);
            let r0 = find(&mut parent, uses[0].triangle);
            for u in &uses[1..] {
                let r = find(&mut parent, u.triangle);
                if r != r0 {
                    parent[r as usize] = r0;
                }
            }
        }
        let mut open = vec![false; self.triangles.len()];
        for e in 0..self.edges.len() {
            if self.edge_kind(e) != EdgeKind::Manifold {
                let r = find(&mut parent, self.edge_uses(e)[0].triangle);
                open[r as usize] = true;
            }
        }
        (0..self.triangles.len())
            .map(|t| !self.degenerate[t] && !open[find(&mut parent, t as u32) as usize])
            .collect()
    }
}

fn kind_of(uses: &[EdgeUse]) -> EdgeKind {
    match uses {
        [_] => EdgeKind::Boundary,
        [a, b] if a.sign != b.sign => EdgeKind::Manifold,
        [_, _] => EdgeKind::Inconsistent,
        _ => EdgeKind::NonManifold,
    }
}

/// Test-only loader of the OBJ files in `assets/models/` (tobj, triangulated, single
/// index), cached per process so several tests share one parse of the big meshes.
#[cfg(test)]
pub(crate) mod test_meshes {
    use super::Mesh;
    use glam::Vec3;
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};

    pub fn load(name: &str) -> &'static Mesh {
        static CACHE: OnceLock<Mutex<HashMap<String, &'static Mesh>>> = OnceLock::new();
        let cache = CACHE.get_or_init(Default::default);
        if let Some(m) = cache.lock().unwrap().get(name) {
            return m;
        }
        let path = format!("{}/assets/models/{name}", env!("CARGO_MANIFEST_DIR"));
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        let (models, _) = tobj::load_obj(&path, &opts).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut mesh = Mesh::default();
        for m in models {
            let part = Mesh {
                positions: m
                    .mesh
                    .positions
                    .chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2]))
                    .collect(),
                normals: m
                    .mesh
                    .normals
                    .chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2]))
                    .collect(),
                indices: m.mesh.indices,
            };
            mesh.append(&part);
        }
        let leaked: &'static Mesh = Box::leak(Box::new(mesh));
        cache.lock().unwrap().insert(name.to_string(), leaked);
        leaked
    }
}

#[cfg(test)]
mod tests {
    use super::test_meshes::load;
    use super::*;
    use crate::geometry::primitives;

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
        assert!(!s.is_closed());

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
        assert!(s.is_closed(), "{s}");
        assert!(a.closed_components().iter().all(|&c| c));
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
        for name in [
            "stanford_dragon_vrip_res4.obj",
            "stanford_dragon_vrip_res3.obj",
        ] {
            stats_of(name);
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
}
