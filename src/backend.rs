//! The seam every backend fills: a validated scene in, an encoded image out. The ash
//! renderer and the CPU reference implement it; a wgpu variant plugs in here and reuses
//! `scene/`, `geometry/`, `lighting/` and the same GLSL.

use crate::render::{DebugView, RenderOptions, RenderOutput, Renderer, Stats};
use crate::scene::Scene;
use crate::{Error, Result};
use std::time::Instant;

pub trait Backend {
    fn name(&self) -> &'static str;
    /// Renders `scene` once (upload included) into 8-bit RGB, tone-mapped and encoded as
    /// the scene says, or the debug view `options` asks for.
    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput>;
}

impl Backend for Renderer {
    fn name(&self) -> &'static str {
        "ash"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        Renderer::render(self, scene, options)
    }
}

/// The CPU ray caster (`reference/`) as a backend.
#[derive(Default)]
pub struct ReferenceBackend;

impl Backend for ReferenceBackend {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<RenderOutput> {
        let started = Instant::now();
        let frame = crate::reference::render(scene);
        let pixels = match options.debug {
            None => frame.encode(scene.render.tonemap, scene.render.encoding),
            Some(DebugView::Normals) => frame.debug_normals(),
            Some(DebugView::ShadowMask) => frame.debug_shadow_mask(options.debug_light),
            Some(DebugView::Stencil) => {
                return Err(Error::input(
                    "--debug",
                    None,
                    "stencil shows the GPU's stencil counts: use --backend ash",
                ))
            }
            Some(DebugView::Cascades) => {
                return Err(Error::input(
                    "--debug",
                    None,
                    "cascades shows which shadow map the GPU reads (the reference casts rays): use --backend ash",
                ))
            }
        };
        let stats = Stats {
            cpu_ms: vec![(
                "reference render".into(),
                started.elapsed().as_secs_f64() * 1e3,
            )],
            ..Stats::default()
        };
        Ok(RenderOutput {
            width: frame.width,
            height: frame.height,
            pixels,
            stats,
        })
    }
}
