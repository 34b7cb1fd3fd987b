//! Test-only loader of the OBJ files in `assets/models/` (tobj, triangulated, single
//! index), cached per process so several tests share one parse of the big meshes.

use crate::geometry::Mesh;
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
