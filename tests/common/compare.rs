//! GPU pixels against the reference backend's, outside its discontinuity mask. A failing
//! comparison writes the GPU image, the reference image and a diff image under
//! target/test-output/ and names them in the panic message.

use senka::reference::Frame;
use senka::render::RenderOutput;
use senka::scene::Scene;
use std::path::PathBuf;

#[derive(Debug)]
pub struct Comparison {
    /// Pixels compared (not masked, not background in both).
    pub compared: usize,
    /// Pixels excluded by the discontinuity mask.
    pub masked: usize,
    /// Largest per-channel difference in 8-bit codes among the compared pixels.
    pub max_diff: u8,
    /// Compared pixels whose difference exceeds the tolerance.
    pub over: usize,
    pub worst: Option<(u32, u32, [u8; 3], [u8; 3])>,
}

pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compares `gpu` with the encoded reference frame; `tolerance` in 8-bit codes.
pub fn compare(
    gpu: &RenderOutput,
    reference: &Frame,
    expected: &[[u8; 3]],
    tolerance: u8,
) -> Comparison {
    assert_eq!((gpu.width, gpu.height), (reference.width, reference.height));
    let mut c = Comparison {
        compared: 0,
        masked: 0,
        max_diff: 0,
        over: 0,
        worst: None,
    };
    for y in 0..gpu.height {
        for x in 0..gpu.width {
            let i = (y * gpu.width + x) as usize;
            if reference.discontinuity[i] {
                c.masked += 1;
                continue;
            }
            if reference.hits[i].is_none() {
                continue;
            }
            c.compared += 1;
            let (a, b) = (gpu.pixels[i], expected[i]);
            let d = (0..3)
                .map(|k| (a[k] as i32 - b[k] as i32).unsigned_abs() as u8)
                .max()
                .unwrap();
            if d > tolerance {
                c.over += 1;
            }
            if d > c.max_diff {
                c.max_diff = d;
                c.worst = Some((x, y, a, b));
            }
        }
    }
    c
}

/// Renders `scene` on both backends and asserts agreement within `tolerance` codes outside
/// the mask, with at least `min_compared` compared pixels. Prints the figures.
pub fn assert_matches_reference(
    name: &str,
    scene: &Scene,
    tolerance: u8,
    min_compared: usize,
) -> (RenderOutput, Frame, Comparison) {
    let gpu = super::render(scene);
    let reference = senka::reference::render(scene);
    let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
    let c = compare(&gpu, &reference, &expected, tolerance);
    println!(
        "{name}: compared {} px, masked {} px, max diff {}/255, over tolerance {}",
        c.compared, c.masked, c.max_diff, c.over
    );
    if c.over > 0 || c.compared < min_compared {
        let files = write_images(name, &gpu, &expected, &reference.discontinuity);
        panic!(
            "{name}: {} px over {tolerance}/255 (max {} at {:?}: gpu vs reference), {} compared (need {min_compared}), {} masked; images: {}",
            c.over,
            c.max_diff,
            c.worst,
            c.compared,
            c.masked,
            files
        );
    }
    (gpu, reference, c)
}

/// Writes actual, expected and an amplified diff (masked pixels blue) and returns their paths.
pub fn write_images(name: &str, gpu: &RenderOutput, expected: &[[u8; 3]], mask: &[bool]) -> String {
    let dir = output_dir();
    let safe: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let paths = [
        dir.join(format!("{safe}.gpu.png")),
        dir.join(format!("{safe}.expected.png")),
        dir.join(format!("{safe}.diff.png")),
    ];
    let diff: Vec<[u8; 3]> = gpu
        .pixels
        .iter()
        .zip(expected)
        .zip(mask)
        .map(|((a, b), m)| {
            if *m {
                return [0, 0, 96];
            }
            let d = (0..3)
                .map(|k| (a[k] as i32 - b[k] as i32).unsigned_abs())
                .max()
                .unwrap();
            [(d * 32).min(255) as u8; 3]
        })
        .collect();
    for (path, px) in paths.iter().zip([&gpu.pixels, &expected.to_vec(), &diff]) {
        senka::output::write_png(path, gpu.width, gpu.height, px, false).unwrap();
    }
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
