//! What the triangles using an edge make it (boundary, manifold, inconsistent,
//! non-manifold), and the counts of each kind over a mesh.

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
    /// Edges whose signed direction sum ([`balance`]) is not 0: every boundary and
    /// inconsistent edge, and the non-manifold edges run more often one way than the
    /// other. A mesh without them is a closed oriented surface (see [`is_closed`]).
    ///
    /// [`is_closed`]: EdgeStats::is_closed
    pub unbalanced_edges: usize,
    /// Triangles with two equal welded corners (dropped from the edge map).
    pub degenerate_triangles: usize,
    /// Triangles with three distinct welded corners but a zero cross product (kept in
    /// the edge map, never cast).
    pub zero_area_triangles: usize,
}

impl EdgeStats {
    /// True when there is at least one edge and every edge is *balanced*: run as often
    /// in one direction as in the other ([`balance`] 0). Such a mesh is a closed oriented
    /// surface in the sense of a 2-cycle (no boundary, no orientation flip), the boundary
    /// of a solid counted with multiplicity (possibly several, possibly inside out),
    /// which is what the classic silhouette volume needs (see `geometry::volume`). It
    /// includes the manifold case ([`is_manifold`](Self::is_manifold)) and non-manifold
    /// edges whose triangles balance, such as a duplicate pair of opposite windings.
    /// Degenerate triangles do not matter: they are not part of the edge map.
    pub fn is_closed(&self) -> bool {
        self.edges > 0 && self.unbalanced_edges == 0
    }

    /// True when every edge is a manifold edge (exactly two triangles, opposite
    /// directions) and there is at least one edge: a closed 2-manifold.
    pub fn is_manifold(&self) -> bool {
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
            "{} triangles, {} welded vertices, {} edges: {} manifold, {} boundary, {} inconsistent, {} non-manifold, \
             {} unbalanced; {} degenerate and {} zero-area triangles; {}",
            self.triangles,
            self.welded_vertices,
            self.edges,
            self.manifold_edges,
            self.boundary_edges,
            self.inconsistent_edges,
            self.non_manifold_edges,
            self.unbalanced_edges,
            self.degenerate_triangles,
            self.zero_area_triangles,
            match (self.is_manifold(), self.is_closed()) {
                (true, _) => "closed manifold",
                (false, true) => "closed, non-manifold (every edge balanced)",
                (false, false) => "not closed",
            }
        )
    }
}

/// What the uses of one edge make it (see the documentation of `geometry::adjacency`).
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

/// The signed direction sum of an edge's uses: triangles running it `v0 -> v1` minus
/// those running it `v1 -> v0`. 0 for a *balanced* edge.
pub fn balance(uses: &[EdgeUse]) -> i32 {
    uses.iter().map(|u| u.sign as i32).sum()
}

pub(super) fn kind_of(uses: &[EdgeUse]) -> EdgeKind {
    match uses {
        [_] => EdgeKind::Boundary,
        [a, b] if a.sign != b.sign => EdgeKind::Manifold,
        [_, _] => EdgeKind::Inconsistent,
        _ => EdgeKind::NonManifold,
    }
}
