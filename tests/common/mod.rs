//! Shared by the GPU tests: one renderer per test binary with the validation layer on
//! (a test fails on any validation message), scene builders, and image comparison.
#![allow(dead_code)]

pub mod compare;
pub mod scenes;
pub mod shadows;
#[cfg(feature = "wgpu")]
pub mod wgpu_log;

use senka::render::{RenderOptions, RenderOutput, Renderer};
use senka::scene::Scene;
use senka::vk::{Context, ContextOptions};
use std::sync::{Mutex, OnceLock};

static RENDERER: OnceLock<Mutex<Renderer>> = OnceLock::new();

/// Turns on the validation layer's synchronisation validation for every instance this
/// process makes from now on: the loader reads the variable when an instance is made, so it
/// is set once, before the first.
pub fn enable_sync_validation() {
    static SYNC_VALIDATION: std::sync::Once = std::sync::Once::new();
    SYNC_VALIDATION.call_once(|| {
        std::env::set_var(
            "VK_LAYER_ENABLES",
            "VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT",
        )
    });
}

/// A context of its own with validation and synchronisation validation on, pinned to
/// lavapipe (a machine with a GPU must not change the tests). No Vulkan device is a
/// failure with the fix, never a skip.
pub fn validating_context() -> Context {
    enable_sync_validation();
    Context::new(&ContextOptions {
        validation: true,
        device: Some("llvmpipe".into()),
        presentation: false,
        ..ContextOptions::default()
    }).unwrap_or_else(|e| {
        panic!("GPU tests need a Vulkan device and the validation layer: {e}\nfix: apt-get install mesa-vulkan-drivers vulkan-validationlayers")
    })
}

/// Fails the test on any validation message, naming what was being done.
pub fn assert_no_messages(messages: Vec<String>, what: &str) {
    assert!(
        messages.is_empty(),
        "{what}: {} validation message(s):\n{}",
        messages.len(),
        messages.join("\n")
    );
}

/// Each GPU backend (ash, and wgpu where built) made afresh with validation on, with a
/// check of its validation messages (`what` names the use) to call after each use.
pub fn each_gpu_backend(
    mut each: impl FnMut(&mut dyn senka::backend::Backend, &mut dyn FnMut(&str)),
) {
    let ctx = validating_context();
    let mut r = Renderer::new(&ctx).expect("renderer");
    each(&mut r, &mut |what| {
        assert_no_messages(ctx.take_validation_messages(), what)
    });
    #[cfg(feature = "wgpu")]
    {
        let _mine = wgpu_log::own_messages();
        let mut w = wgpu_log::renderer();
        each(&mut w, &mut |what| {
            assert_no_messages(wgpu_log::take(), what)
        });
    }
}

/// The test binary's renderer.
fn renderer() -> &'static Mutex<Renderer> {
    RENDERER.get_or_init(|| Mutex::new(Renderer::new(&validating_context()).expect("renderer")))
}

/// Renders with the ash backend and fails on any validation message.
pub fn render_with(scene: &Scene, options: &RenderOptions) -> RenderOutput {
    let mut r = renderer().lock().unwrap_or_else(|p| p.into_inner());
    let _ = r.context().take_validation_messages();
    let out = r.render(scene, options).expect("ash render");
    assert_no_messages(r.context().take_validation_messages(), "render");
    out
}

pub fn render(scene: &Scene) -> RenderOutput {
    render_with(scene, &RenderOptions::default())
}

pub fn pixel(out: &RenderOutput, x: u32, y: u32) -> [u8; 3] {
    out.pixels[(y * out.width + x) as usize]
}

/// round(255 * clamp(v)): the linear encoding of docs/interface.md.
pub fn linear_code(v: f32) -> u8 {
    (255.0 * v.clamp(0.0, 1.0)).round() as u8
}

pub fn assert_close(actual: [u8; 3], expected: [u8; 3], tolerance: u8, what: &str) {
    for c in 0..3 {
        let d = (actual[c] as i32 - expected[c] as i32).unsigned_abs();
        assert!(
            d <= tolerance as u32,
            "{what}: got {actual:?}, expected {expected:?} (tolerance {tolerance})"
        );
    }
}

/// round(255 * clamp(c)) per channel.
pub fn linear_codes(c: glam::Vec3) -> [u8; 3] {
    [linear_code(c.x), linear_code(c.y), linear_code(c.z)]
}

/// The reference's rays through the four MSAA sample positions of pixel (x, y).
pub fn msaa_samples(
    reference: &senka::reference::Reference,
    x: u32,
    y: u32,
) -> Vec<senka::reference::Sample> {
    senka::spec::MSAA4_POSITIONS
        .iter()
        .map(|o| reference.sample(glam::Vec2::new(x as f32 + o[0], y as f32 + o[1])))
        .collect()
}

/// The linear code of the four samples' average colour: what msaa = 4 resolves to.
pub fn resolved_code(samples: &[senka::reference::Sample]) -> [u8; 3] {
    linear_codes(samples.iter().map(|s| s.color).sum::<glam::Vec3>() / samples.len() as f32)
}

/// A Radiance .hdr of `w` x `h` texels, each `f(u, v)` at its centre.
pub fn write_hdr(path: &std::path::Path, w: usize, h: usize, f: impl Fn(f32, f32) -> [f32; 3]) {
    let mut texels = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            texels.push(image::Rgb(f(u, v)));
        }
    }
    let file = std::fs::File::create(path).unwrap();
    image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
        .encode(&texels, w, h)
        .unwrap();
}

/// A scene file's text: a white Lambertian sphere (ka 0, kd 1) filling the middle of a 48 x
/// 48 linear image, with `environment` (an `[environment]` table or nothing) and `render`
/// (more `[render]` keys).
pub fn environment_sphere(environment: &str, render: &str) -> String {
    format!(
        r#"
[render]
width = 48
height = 48
encoding = "linear"
{render}
[camera]
position = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
{environment}
[[material]]
name = "white"
brdf = "lambert"
ka = 0.0
kd = 1.0
[[object]]
primitive = "sphere"
segments = 48
rings = 24
material = "white"
"#
    )
}
