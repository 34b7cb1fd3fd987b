//! Notes a driver (not the validation layer) sends through the debug messenger as GENERAL
//! messages about valid SPIR-V, each with the reason it is not a defect. Both backends'
//! collectors leave them out: the ash context's messenger (vk/debug.rs) and, from
//! wgpu-hal's messenger, the wgpu tests' (tests/common/wgpu_log.rs).
//! - Mesa 22.3's SPIR-V front end (lavapipe) says it ignores `Invariant` on the
//!   gl_PerVertex member that glslang decorates for `invariant gl_Position`. The decoration
//!   is valid SPIR-V (and honoured by other drivers); llvmpipe compiles the shared position
//!   function identically in every pass, which the depth-EQUAL tests check pixel by pixel.
//!   (naga writes gl_Position as a variable of its own, so only the modules that reach the
//!   driver untranslated raise it: ash's and `wgpu-passthrough`'s.)
pub const KNOWN: &[&str] = &["Decoration not allowed on struct members: SpvDecorationInvariant"];

/// Whether a GENERAL message's text is one of the known notes.
pub fn is_known(text: &str) -> bool {
    KNOWN.iter().any(|n| text.contains(n))
}
