//! The default scene against its golden image, and against the reference backend.

use crate::common;

use common::compare::{assert_matches_reference, output_dir, write_images};
use std::path::Path;

fn default_scene() -> senka::scene::Scene {
    senka::scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml"))
        .unwrap()
}

/// Tolerance: every pixel within 2/255 per channel, except at most 0.1% of the pixels
/// (edge pixels whose coverage another rasterizer may decide differently).
#[test]
fn default_scene_matches_its_golden_image() {
    let scene = default_scene();
    let out = common::render(&scene);
    let (w, h, golden) = senka::output::read_png(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/default.png"),
    )
    .unwrap();
    assert_eq!((w, h), (out.width, out.height));
    let diffs: Vec<u8> = out
        .pixels
        .iter()
        .zip(&golden)
        .map(|(a, b)| {
            (0..3)
                .map(|k| (a[k] as i32 - b[k] as i32).unsigned_abs() as u8)
                .max()
                .unwrap()
        })
        .collect();
    let over = diffs.iter().filter(|d| **d > 2).count();
    let max = diffs.iter().copied().max().unwrap();
    println!(
        "default scene vs golden: {over} of {} px over 2/255, max diff {max}/255",
        diffs.len()
    );
    if over * 1000 > diffs.len() {
        let files = write_images(
            "default vs golden",
            &out,
            &golden,
            &vec![false; golden.len()],
        );
        panic!("{over} px differ from tests/golden/default.png by more than 2/255 (max {max}); images: {files} (in {})", output_dir().display());
    }
}

/// The ash and reference backends agree on the default scene outside the discontinuity mask.
#[test]
fn default_scene_matches_the_reference() {
    let mut scene = default_scene();
    scene.render.encoding = senka::scene::Encoding::Linear;
    // Measured: 204,000 surface px compared, the mask 4.1% of the image.
    assert_matches_reference("default scene", &scene, 2, 200_000, 0.055);
}
