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
//! Independently of the kind, an edge is *balanced* when as many of its triangles run
//! it one way as the other (the signed direction sum, [`balance`], is 0): manifold
//! edges are, boundary and inconsistent edges are not, a non-manifold edge may be
//! either (two triangles each way, as where a duplicate pair of opposite windings
//! meets the rest of the surface, is balanced). A set of triangles whose edges are all
//! balanced is a closed oriented surface (a 2-cycle), which is what the closed volume
//! rule needs ([`Adjacency::closed_components`], `geometry::volume`).
//!
//! Triangles with two equal welded corners are *degenerate*: they are left out of the
//! edge map (their edges cancel: `a->b` and `b->a`). Triangles with three distinct
//! corners but zero area (collinear corners) stay in the map, so a sliver that fills a
//! T-junction does not open a closed mesh; they are counted in
//! [`EdgeStats::zero_area_triangles`] and cast nothing.
//!
//! Welding is in `weld.rs`, the edge kinds and their counts in `edges.rs`, the edge map
//! ([`Adjacency`]) here.

mod edges;
#[cfg(test)]
pub(crate) mod test_meshes;
#[cfg(test)]
mod tests;
mod weld;

pub use edges::{balance, EdgeKind, EdgeStats, EdgeUse};
pub use weld::weld;

use super::Mesh;
use crate::config::WELD_EPSILON;
use edges::kind_of;
use glam::Vec3;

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
            stats.unbalanced_edges += (balance(&uses[i..j]) != 0) as usize;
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

    /// The signed direction sum of edge `e` ([`balance`]); 0 for a balanced edge.
    pub fn edge_balance(&self, e: usize) -> i32 {
        balance(self.edge_uses(e))
    }

    /// Per triangle: whether its connected component (triangles joined through shared
    /// edges of any kind) is a closed surface on its own: every edge of the component
    /// is balanced ([`Adjacency::edge_balance`] 0), so it has no boundary edge and no
    /// orientation flip, though edges may carry more than two triangles (manifold
    /// components are the special case of exactly two per edge). Every use of an edge
    /// lies in one component, so each closed component is a 2-cycle by itself.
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
            if self.edge_balance(e) != 0 {
                let r = find(&mut parent, self.edge_uses(e)[0].triangle);
                open[r as usize] = true;
            }
        }
        (0..self.triangles.len())
            .map(|t| !self.degenerate[t] && !open[find(&mut parent, t as u32) as usize])
            .collect()
    }
}
