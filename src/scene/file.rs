//! Scene files (TOML, INTERFACE.md) to a validated [`Scene`]. (Stub: being written.)
use super::Scene;
use crate::Result;
use std::path::Path;

/// Reads and validates the scene file at `path`; meshes are resolved relative to it.
pub fn load(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path).map_err(|e| crate::Error::io(path, e))?;
    parse(&text, path)
}

/// Parses scene TOML as if read from `path` (which names it in errors and anchors relative paths).
pub fn parse(_text: &str, path: &Path) -> Result<Scene> {
    Err(crate::Error::input(
        path,
        None,
        "scene loading is not written yet",
    ))
}
