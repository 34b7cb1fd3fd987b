//! What a frame is asked for besides the scene itself, as the planner takes it (a
//! backend's `RenderOptions` and the image it reads back).

use crate::codes::DebugView;

/// What a frame is asked to show besides the scene itself (a backend's `RenderOptions`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Request {
    pub debug: Option<DebugView>,
    /// Scene index of the light the debug views show.
    pub debug_light: usize,
    /// D3 debug: every shadow volume goes to infinity (`volumes::extract`).
    pub infinite_extrusion: bool,
    /// The linear image is read back (`Step::ReadLinear`) instead of the encoded one: the
    /// HDR target holds the whole frame (no fused step), before tone mapping.
    pub linear: bool,
}
