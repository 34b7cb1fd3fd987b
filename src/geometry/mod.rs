//! Pure-CPU geometry: triangle meshes, the scene primitives, bounds, and the edge
//! structures shadow volumes are built from. Nothing here knows about Vulkan.

pub mod adjacency;
mod bounds;
pub mod cascades;
mod closed;
pub mod light_space;
mod mesh;
pub mod planar;
pub mod primitives;
pub mod volume;

pub use bounds::Aabb;
pub use closed::{inward_volume, is_closed, signed_volume};
pub use mesh::{FlatPlane, Mesh};
