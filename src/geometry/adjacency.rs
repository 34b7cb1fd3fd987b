//! Mesh adjacency: welded edges, boundary and non-manifold counts. (Stub.)
