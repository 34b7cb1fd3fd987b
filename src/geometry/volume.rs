//! Shadow-volume geometry (D3) built on the CPU from mesh adjacency. (Stub.)
