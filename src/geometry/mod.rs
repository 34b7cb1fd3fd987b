//! Pure-CPU geometry: triangle meshes, the scene primitives, bounds, and the edge
//! structures shadow volumes are built from. Nothing here knows about Vulkan.

mod bounds;
mod mesh;
pub mod primitives;

pub use bounds::Aabb;
pub use mesh::Mesh;
