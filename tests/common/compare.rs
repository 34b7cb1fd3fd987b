//! GPU pixels against the reference backend's, outside its discontinuity mask. Every pixel
//! outside the mask is compared, the background included: where the reference's ray hits
//! nothing the GPU must show the background too, so geometry drawn where there is none
//! fails. A failing comparison writes the GPU image, the reference image and a diff image
//! under target/test-output/ and names them in the message.
//!
//! Each comparison states three bounds: the tolerance in 8-bit codes, the fewest surface
//! pixels it must compare (so a frame the mask swallows cannot pass by comparing nothing)
//! and the largest share of the image the mask may cover (measured per test, with margin).

use senka::reference::Frame;
use senka::render::RenderOutput;
use senka::scene::Scene;
use std::path::PathBuf;

#[derive(Debug, Clone)]
pub struct Comparison {
    /// Pixels compared: outside the mask, surface and background.
    pub compared: usize,
    /// Of those, pixels where the reference hits a surface.
    pub surface: usize,
    /// Of those, pixels where the reference sees the background.
    pub background: usize,
    /// Pixels excluded by the discontinuity mask.
    pub masked: usize,
    /// Every pixel of the image.
    pub total: usize,
    /// Largest per-channel difference in 8-bit codes among the compared pixels.
    pub max_diff: u8,
    /// Compared pixels whose difference exceeds the tolerance.
    pub over: usize,
    /// Of those, background pixels (the GPU drew something where the reference sees none).
    pub over_background: usize,
    /// The worst pixel: (x, y, gpu, expected).
    pub worst: Option<(u32, u32, [u8; 3], [u8; 3])>,
}

impl Comparison {
    /// Masked pixels as a fraction of the image.
    pub fn masked_share(&self) -> f64 {
        self.masked as f64 / self.total.max(1) as f64
    }
}

impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "compared {} px ({} surface, {} background), masked {} px ({:.1}% of {}), max diff {}/255, over tolerance {} ({} on background)",
            self.compared,
            self.surface,
            self.background,
            self.masked,
            100.0 * self.masked_share(),
            self.total,
            self.max_diff,
            self.over,
            self.over_background
        )
    }
}

/// What a comparison must satisfy.
#[derive(Debug, Clone, Copy)]
pub struct Bounds {
    /// Largest allowed per-channel difference in 8-bit codes.
    pub tolerance: u8,
    /// Fewest surface pixels (outside the mask) compared.
    pub min_surface: usize,
    /// Largest fraction of the image the mask may cover.
    pub max_masked: f64,
}

pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compares `gpu` with `expected` (an image the size of the reference frame) at every pixel
/// outside `reference.discontinuity`; `tolerance` in 8-bit codes.
pub fn compare(
    gpu: &RenderOutput,
    reference: &Frame,
    expected: &[[u8; 3]],
    tolerance: u8,
) -> Comparison {
    assert_eq!((gpu.width, gpu.height), (reference.width, reference.height));
    assert_eq!(gpu.pixels.len(), expected.len());
    let mut c = Comparison {
        compared: 0,
        surface: 0,
        background: 0,
        masked: 0,
        total: gpu.pixels.len(),
        max_diff: 0,
        over: 0,
        over_background: 0,
        worst: None,
    };
    for y in 0..gpu.height {
        for x in 0..gpu.width {
            let i = (y * gpu.width + x) as usize;
            if reference.discontinuity[i] {
                c.masked += 1;
                continue;
            }
            let background = reference.hits[i].is_none();
            c.compared += 1;
            if background {
                c.background += 1;
            } else {
                c.surface += 1;
            }
            let (a, b) = (gpu.pixels[i], expected[i]);
            let d = (0..3)
                .map(|k| (a[k] as i32 - b[k] as i32).unsigned_abs() as u8)
                .max()
                .unwrap();
            if d > tolerance {
                c.over += 1;
                c.over_background += background as usize;
            }
            if d > c.max_diff {
                c.max_diff = d;
                c.worst = Some((x, y, a, b));
            }
        }
    }
    c
}

/// [`compare`], then the bounds: `Err` says which failed (and names the images written).
pub fn check(
    name: &str,
    gpu: &RenderOutput,
    reference: &Frame,
    expected: &[[u8; 3]],
    bounds: Bounds,
) -> Result<Comparison, String> {
    let c = compare(gpu, reference, expected, bounds.tolerance);
    let mut failures = vec![];
    if c.over > 0 {
        failures.push(format!(
            "{} px over {}/255 ({} of them on the reference's background; max {} at {:?}: gpu vs expected)",
            c.over, bounds.tolerance, c.over_background, c.max_diff, c.worst
        ));
    }
    if c.surface < bounds.min_surface {
        failures.push(format!(
            "{} surface px compared (need {})",
            c.surface, bounds.min_surface
        ));
    }
    if c.masked_share() > bounds.max_masked {
        failures.push(format!(
            "the mask covers {:.2}% of the image (at most {:.2}%)",
            100.0 * c.masked_share(),
            100.0 * bounds.max_masked
        ));
    }
    if failures.is_empty() {
        return Ok(c);
    }
    let files = write_images(name, gpu, expected, &reference.discontinuity);
    Err(format!(
        "{name}: {}; {c}; images: {files}",
        failures.join("; ")
    ))
}

/// Renders `scene` on both backends and asserts agreement within `tolerance` codes outside
/// the mask, with at least `min_surface` surface pixels compared and the mask covering at
/// most `max_masked` of the image. Prints the figures.
pub fn assert_matches_reference(
    name: &str,
    scene: &Scene,
    tolerance: u8,
    min_surface: usize,
    max_masked: f64,
) -> (RenderOutput, Frame, Comparison) {
    let gpu = super::render(scene);
    let reference = senka::reference::render(scene);
    let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
    let bounds = Bounds {
        tolerance,
        min_surface,
        max_masked,
    };
    match check(name, &gpu, &reference, &expected, bounds) {
        Ok(c) => {
            println!("{name}: {c}");
            (gpu, reference, c)
        }
        Err(e) => panic!("{e}"),
    }
}

/// A textured scene against the reference: within [`TEXTURE_TOLERANCE`] outside the mask
/// but for at most 0.1% of the surface pixels, which stay within [`TEXTURE_OUTLIER`]. A
/// texture's dark line on a light ground, minified, is where the GPU's approximate level of
/// detail and filter weights (docs/interface.md "Textures") move a pixel most: Spot's eye
/// outline measured 11/255 at one pixel of 6,201.
pub fn assert_matches_reference_textured(
    name: &str,
    scene: &Scene,
    min_surface: usize,
    max_masked: f64,
) -> (RenderOutput, Frame, Comparison) {
    let (gpu, reference, c) =
        assert_matches_reference(name, scene, TEXTURE_OUTLIER, min_surface, max_masked);
    let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
    let strict = compare(&gpu, &reference, &expected, TEXTURE_TOLERANCE);
    println!("{name}: {} px over {TEXTURE_TOLERANCE}/255", strict.over);
    if strict.over as f64 > 0.001 * strict.surface as f64 {
        let images = write_images(name, &gpu, &expected, &reference.discontinuity);
        panic!(
            "{name}: {} px over {TEXTURE_TOLERANCE}/255 (at most 0.1% of {} surface px); {images}",
            strict.over, strict.surface
        );
    }
    (gpu, reference, c)
}

/// Mean and 99th percentile of |gpu - expected| in codes, over every channel of the surface
/// pixels the reference's mask keeps (`hits` set, no discontinuity).
pub fn surface_error_spread(
    gpu: &RenderOutput,
    reference: &Frame,
    expected: &[[u8; 3]],
) -> (f64, u8) {
    let mut d: Vec<u8> = vec![];
    for (i, (g, e)) in gpu.pixels.iter().zip(expected).enumerate() {
        if reference.discontinuity[i] || reference.hits[i].is_none() {
            continue;
        }
        d.extend((0..3).map(|k| g[k].abs_diff(e[k])));
    }
    assert!(!d.is_empty(), "no surface pixel compared");
    d.sort_unstable();
    let mean = d.iter().map(|&v| v as f64).sum::<f64>() / d.len() as f64;
    (mean, d[d.len() * 99 / 100])
}

/// A scene lit by an `[environment]` against the reference: the GPU's split sum
/// (src/plan/environment.rs) is an approximation of the reference's integral, so it is
/// held to a mean and a 99th percentile over the kept surface pixels (`spread`; the goal is
/// [`ENVIRONMENT_SPREAD`], which tests/environment_gpu.rs measures) and every pixel to
/// [`ENVIRONMENT_OUTLIER`].
pub fn assert_matches_reference_environment(
    name: &str,
    scene: &Scene,
    min_surface: usize,
    max_masked: f64,
    (max_mean, max_p99): (f64, u8),
) -> (RenderOutput, Frame, Comparison) {
    let (gpu, reference, c) =
        assert_matches_reference(name, scene, ENVIRONMENT_OUTLIER, min_surface, max_masked);
    let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
    let (mean, p99) = surface_error_spread(&gpu, &reference, &expected);
    println!("{name}: mean {mean:.2}/255, 99th percentile {p99}/255");
    if mean > max_mean || p99 > max_p99 {
        let images = write_images(name, &gpu, &expected, &reference.discontinuity);
        panic!("{name}: mean {mean:.2}/255, 99th percentile {p99}/255 (bounds {max_mean}, {max_p99}); {images}");
    }
    (gpu, reference, c)
}

/// See [`assert_matches_reference_environment`]: mean and 99th percentile, in codes. The
/// goal was 2 and 8; under a smooth map the split sum reaches 10.
pub const ENVIRONMENT_SPREAD: (f64, u8) = (2.0, 10);
/// A map with small bright lights (assets/environment/studio.hdr) seen in a roughness-0.1
/// sphere is where the split sum is worst: 60/255 at one pixel of 6,344 measured.
pub const ENVIRONMENT_OUTLIER: u8 = 64;
/// The same studio map over a whole sphere grid: mean 4.65, 99th percentile 28 measured
/// (the goal of 2 and 8 is not met there).
pub const STUDIO_MAP_SPREAD: (f64, u8) = (5.0, 30);

/// See [`assert_matches_reference_textured`].
pub const TEXTURE_TOLERANCE: u8 = 5;
pub const TEXTURE_OUTLIER: u8 = 16;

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
