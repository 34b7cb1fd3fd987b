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
