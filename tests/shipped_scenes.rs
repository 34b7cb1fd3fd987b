//! Every scene under assets/scenes/ (the benchmark scenes too) loads and renders small on
//! the ash backend with zero validation messages, and matches the reference backend where
//! the reference is quick enough to run (every scene but the benchmark's dragon; with
//! refraction off, which is what the ash backend draws).

use crate::common;

use common::compare::{
    assert_matches_reference, assert_matches_reference_environment,
    assert_matches_reference_textured, ENVIRONMENT_SPREAD, STUDIO_MAP_SPREAD,
};
use senka::scene::Overrides;
use std::path::Path;

/// Every shipped scene but the environment-lit ones (below).
#[test]
fn every_shipped_scene_loads_and_renders() {
    check_shipped(false);
}

/// The environment-lit scenes: their reference integrates the environment per pixel, the
/// costliest references here, so they are a test of their own that runs beside the rest.
#[test]
fn every_shipped_environment_scene_loads_and_renders() {
    check_shipped(true);
}

/// Renders each shipped scene that has an environment (`environment`) or has none at 128 x
/// 96 and holds it to the reference (bench scenes: rendered only).
fn check_shipped(environment: bool) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let all = common::scenes::shipped(&root);
    assert!(all.len() >= 8, "{all:?}");
    let mut checked = 0;
    for path in all {
        let mut s = senka::scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = path.strip_prefix(&root).unwrap().display().to_string();
        // Held by tests/environment_gpu.rs to tighter bounds (a 99th percentile of 8/255, on
        // both backends, with a negative control): its reference is not computed twice.
        if s.environment.is_some() != environment || name == "environment/spheres_sky.toml" {
            continue;
        }
        checked += 1;
        s.apply(&Overrides {
            width: Some(128),
            height: Some(96),
            ..Overrides::default()
        });
        if name.starts_with("bench") {
            let out = common::render(&s);
            assert_eq!(out.pixels.len(), 128 * 96, "{name}");
            println!("{name}: rendered");
        } else {
            // The ash backend draws the refraction-free model (T1 is the reference's alone).
            s.render.refraction = false;
            // At 128 x 96 silhouettes and shadow edges are a large share of the image.
            if environment {
                let spread = match name.ends_with("spheres_map.toml") {
                    true => STUDIO_MAP_SPREAD,
                    false => ENVIRONMENT_SPREAD,
                };
                assert_matches_reference_environment(&name, &s, 1_000, 0.3, spread);
            } else if s.materials.iter().any(|m| m.kd_texture.is_some()) {
                assert_matches_reference_textured(&name, &s, 1_000, 0.3);
            } else {
                assert_matches_reference(&name, &s, 2, 1_000, 0.3);
            }
        }
    }
    // Neither half may be empty: both kinds of scene are shipped.
    assert!(
        checked >= 2,
        "{checked} shipped scenes with environment = {environment}"
    );
}
