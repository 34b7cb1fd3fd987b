//! `--debug environment` on the reference backend: what the environment light adds to the
//! surface each camera ray hits (docs/interface.md section 1, "Debug views"), as the GPU's
//! debug view shows it: the same scene with everything else taken away. No lights, no
//! ambient, no emission, no mirror reflection (a debug view shows the surfaces the camera's
//! rays hit), transparent surfaces drawn as opaque ones, a black background, no exposure;
//! the reference then integrates the environment alone (`environment.rs`).

use crate::scene::Scene;
use glam::Vec3;

/// `scene` with only its environment left to light it.
pub fn environment_only(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.lights.clear();
    s.ambient = Vec3::ZERO;
    for m in &mut s.materials {
        m.emissive = Vec3::ZERO;
        m.mirror = false;
        m.transmission = 0.0;
    }
    s.render.background = Vec3::ZERO;
    s.render.background_environment = false;
    s.render.exposure = 0.0;
    s.render.refraction = false;
    s
}
