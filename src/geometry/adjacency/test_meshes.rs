//! Test-only loader of the OBJ files in `assets/models/` (`scene::obj::load_mesh`),
//! cached per process so several tests share one parse of the big meshes.

use crate::geometry::Mesh;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

pub fn load(name: &str) -> &'static Mesh {
    static CACHE: OnceLock<Mutex<HashMap<String, &'static Mesh>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(m) = cache.lock().unwrap().get(name) {
        return m;
    }
    let path = format!("{}/assets/models/{name}", env!("CARGO_MANIFEST_DIR"));
    let mesh =
        crate::scene::obj::load_mesh(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    let leaked: &'static Mesh = Box::leak(Box::new(mesh));
    cache.lock().unwrap().insert(name.to_string(), leaked);
    leaked
}

/// The unit plane of `primitives::plane` with every triangle also in the opposite
/// winding: its outer edges carry one triangle each way (manifold), the diagonal four
/// (non-manifold, balanced), so it is closed: a zero-thickness solid.
pub fn two_sided_plane() -> Mesh {
    let mut m = crate::geometry::primitives::plane(glam::Vec2::splat(1.0));
    let back: Vec<u32> = m
        .indices
        .chunks_exact(3)
        .flat_map(|c| [c[0], c[2], c[1]])
        .collect();
    m.indices.extend(back);
    m
}

/// The unit cube with a two-sided square fin on its edge x = y = 0.5, reaching out to
/// x = y = 1 in the plane x = y: the cube edge carries four triangles (two each way),
/// the fin's diagonal four, its other edges two. One closed, non-manifold component.
pub fn cube_with_fin() -> Mesh {
    use glam::Vec3;
    let mut m = crate::geometry::primitives::cube();
    let fin = [
        Vec3::new(0.5, 0.5, -0.5),
        Vec3::new(0.5, 0.5, 0.5),
        Vec3::new(1.0, 1.0, 0.5),
        Vec3::new(1.0, 1.0, -0.5),
    ];
    let normal = Vec3::new(-1.0, 1.0, 0.0).normalize();
    m.append(&Mesh {
        positions: fin.to_vec(),
        normals: vec![normal; 4],
        indices: vec![0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2],
        ..Mesh::default()
    });
    m
}

/// The unit cube with one face (two triangles) repeated in the same winding: no
/// boundary edge, but the face's four outer edges are run twice one way and once the
/// other (unbalanced), so the mesh is not closed.
pub fn cube_with_doubled_face() -> Mesh {
    let mut m = crate::geometry::primitives::cube();
    let face: Vec<u32> = m.indices[..6].to_vec();
    m.indices.extend(face);
    m
}
