//! The wgpu backend's two ways for a draw to find its object and material (`DrawData`)
//! draw the same image, and the same as the ash backend: for every shipped scene whose
//! steps the wgpu backend draws, and scenes built here with an object (and a material) per
//! draw in an order other than the objects' (so a wrong instance shows), at 128 x 96,
//! Instanced against DynamicOffsets and Instanced against ash agree within 1/255 per
//! channel on at least 99.9% of the pixels (for the shipped scenes, this is also
//! tests/wgpu_equivalence.rs's comparison with ash). One renderer of each kind draws every scene in
//! turn, so the frame it keeps between frames (grown, its targets made again) is under
//! test too; a scene drawn again after the others gives the same image. The validation
//! layer is on and any message fails a test; a negative control shows that a message is
//! caught. The specialised modules handed to the driver untranslated (`wgpu-passthrough`)
//! draw ash's images too. The per-step GPU times are named as the ash backend names its steps.
#![cfg(feature = "wgpu")]

use crate::common;

use common::scenes::{add_material, add_object, shadow_stage, stage_light, Shipped};
use common::wgpu_log;
use glam::{Mat4, Vec3};
use senka::backend::Backend;
use senka::codes::{Brdf, Shading};
use senka::geometry::primitives;
use senka::render::{RenderOptions, RenderOutput};
use senka::scene::{Material, Overrides, Scene, ShadowTechnique};
use senka::wgpu_backend::{DrawData, ShaderPath, WgpuRenderer};
use std::path::Path;

fn take_messages() -> Vec<String> {
    let performance = wgpu_log::take_performance();
    if !performance.is_empty() {
        println!("({} performance warnings, not counted)", performance.len());
    }
    wgpu_log::take()
}

/// The test's claim on its thread's messages (`wgpu_log::own_messages`), with the logger
/// installed and none left from before.
fn own_messages() -> wgpu_log::OwnMessages {
    let guard = wgpu_log::own_messages();
    common::enable_sync_validation();
    guard
}

fn renderer(draw_data: DrawData) -> WgpuRenderer {
    renderer_with(draw_data, ShaderPath::Naga)
}

/// A validating wgpu renderer on lavapipe whose draws find their records by `draw_data`
/// and whose modules reach the driver by `path`.
fn renderer_with(draw_data: DrawData, path: ShaderPath) -> WgpuRenderer {
    WgpuRenderer::with_modes(Some("llvmpipe"), true, draw_data, path)
        .unwrap_or_else(|e| panic!("the wgpu tests need lavapipe and the validation layer: {e}"))
}

fn small(mut s: Scene) -> Scene {
    s.apply(&Overrides {
        width: Some(128),
        height: Some(96),
        ..Overrides::default()
    });
    s
}

/// A wgpu render, failing on any validation message or refusal.
fn render(wgpu: &mut WgpuRenderer, name: &str, scene: &Scene) -> RenderOutput {
    take_messages();
    let result = wgpu.render(scene, &RenderOptions::default());
    let messages = take_messages();
    assert!(
        messages.is_empty(),
        "{name} ({:?}): wgpu validation messages:\n{}",
        wgpu.draw_data(),
        messages.join("\n")
    );
    result.unwrap_or_else(|e| panic!("{name} ({:?}): {e}", wgpu.draw_data()))
}

/// How two images agree: pixels equal, pixels within 1/255, the largest difference.
struct Agreement {
    equal: usize,
    within: usize,
    max: u8,
    pixels: usize,
}

fn agreement(a: &RenderOutput, b: &RenderOutput) -> Agreement {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let diff = |p: &[u8; 3], q: &[u8; 3]| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap();
    let diffs: Vec<u8> = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| diff(p, q))
        .collect();
    Agreement {
        equal: diffs.iter().filter(|&&d| d == 0).count(),
        within: diffs.iter().filter(|&&d| d <= 1).count(),
        max: diffs.iter().copied().max().unwrap_or(0),
        pixels: diffs.len(),
    }
}

impl Agreement {
    fn check(&self, what: &str) {
        let share = self.within as f64 / self.pixels as f64;
        println!(
            "{what}: {} of {} pixels equal, {:.3}% within 1/255, max {}/255",
            self.equal,
            self.pixels,
            100.0 * share,
            self.max
        );
        assert!(
            share >= 0.999,
            "{what}: only {:.3}% within 1/255",
            100.0 * share
        );
    }
}

/// The shadow stage with every object of a material of its own, and twelve spheres of
/// twelve more (every BRDF, each shading model, one mirrored by a negative scale): the
/// draws are sorted by their group and depth, not by object, so a draw reading another
/// object's record or material shows.
fn many_objects() -> Scene {
    let mut s = shadow_stage(128, true);
    s.lights.push(stage_light("point", ShadowTechnique::Pcf));
    s.lights
        .push(stage_light("directional", ShadowTechnique::Map));
    for (i, o) in s.objects.iter_mut().enumerate() {
        let hue = Vec3::new(0.2 + 0.2 * i as f32, 0.7 - 0.15 * i as f32, 0.4);
        s.materials.push(Material {
            ka: hue * 0.5,
            kd: hue,
            ..s.materials[o.material].clone()
        });
        o.material = s.materials.len() - 1;
    }
    let shadings = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    for i in 0..12 {
        let brdf = Brdf::ALL[i % Brdf::ALL.len()];
        let material = add_material(
            &mut s,
            Material {
                brdf,
                ka: Vec3::new(0.1, 0.05 * i as f32, 0.3),
                kd: Vec3::new(0.9 - 0.07 * i as f32, 0.3, 0.06 * i as f32),
                ks: Vec3::splat(0.4),
                roughness: 0.3,
                ..Material::default()
            },
        );
        let at = Vec3::new(-2.2 + 0.4 * i as f32, 0.25, 1.4 - 0.1 * i as f32);
        let mirror = if i == 5 { -1.0 } else { 1.0 };
        let model =
            Mat4::from_translation(at) * Mat4::from_scale(Vec3::new(mirror, 1.0, 1.0) * 0.2);
        let object = add_object(&mut s, primitives::sphere(16, 8), model, material);
        s.objects[object].shading = Some(shadings[i % 3]);
    }
    small(s)
}

/// The built scenes: the many objects at 1 and 4 samples (the forward steps), each
/// shading model for all of them.
fn built_scenes() -> Vec<(String, Scene)> {
    let mut out = vec![("many objects".to_string(), many_objects())];
    let mut ms = many_objects();
    ms.render.msaa = 4;
    out.push(("many objects, 4 samples".into(), ms));
    for shading in [Shading::Flat, Shading::Gouraud] {
        let mut s = many_objects();
        s.objects.iter_mut().for_each(|o| o.shading = Some(shading));
        out.push((format!("many objects, all {shading:?}"), s));
    }
    out
}

/// The shipped scenes of `part`, bench/many_objects.toml's 4,096 draws among them (before
/// the wgpu shaders were specialised, its draws at dynamic offsets took lavapipe's JIT past
/// 10 GB).
fn shipped_scenes(part: Shipped) -> Vec<(String, Scene)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut out = vec![];
    for path in common::scenes::shipped_part(&root, part) {
        let mut s = senka::scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        s.render.refraction = false;
        let name = path.strip_prefix(&root).unwrap().display().to_string();
        out.push((name, small(s)));
    }
    out
}

/// Each of `scenes` drawn by instance and at dynamic offsets; with `ash`, also against the
/// ash backend. Then the first again, after the kept frame grew and was made again for the
/// others. Returns the names compared.
fn instanced_agree(scenes: Vec<(String, Scene)>, ash: bool) -> Vec<String> {
    let _mine = own_messages();
    let mut instanced = renderer(DrawData::Instanced);
    let mut dynamic = renderer(DrawData::DynamicOffsets);
    let mut compared = vec![];
    let mut first: Option<(String, Scene, RenderOutput)> = None;
    for (name, scene) in scenes {
        let a = render(&mut instanced, &name, &scene);
        let b = render(&mut dynamic, &name, &scene);
        agreement(&a, &b).check(&format!("{name}: instanced vs dynamic offsets"));
        if ash {
            let ash = common::render_with(&scene, &RenderOptions::default());
            agreement(&a, &ash).check(&format!("{name}: instanced vs ash"));
        }
        compared.push(name.clone());
        if first.is_none() {
            first = Some((name, scene, a));
        }
    }
    let (name, scene, image) = first.expect("a scene compared");
    let again = render(&mut instanced, &name, &scene);
    assert!(
        again.pixels == image.pixels,
        "{name}: drawn again after {} other scenes, {} pixels differ",
        compared.len() - 1,
        agreement(&again, &image).pixels - agreement(&again, &image).equal
    );
    compared
}

/// The shipped scenes of `part`, instanced (the default) against dynamic offsets and ash:
/// tests/wgpu_equivalence.rs's comparison of the wgpu backend with ash for the shipped
/// scenes, made here with the instanced images this test draws anyway.
fn shipped_agree(part: Shipped) {
    let compared = instanced_agree(shipped_scenes(part), true);
    assert!(
        compared.len() >= common::scenes::shipped_at_least(part),
        "{part:?}: compared {compared:?}"
    );
}

#[test]
fn instanced_images_equal_dynamic_offset_images_of_the_shipped_lecture_scenes() {
    shipped_agree(Shipped::Lecture);
}

#[test]
fn instanced_images_equal_dynamic_offset_images_of_the_shipped_bench_scenes() {
    shipped_agree(Shipped::Bench);
}

#[test]
fn instanced_images_equal_dynamic_offset_images_of_the_shipped_environment_scenes() {
    shipped_agree(Shipped::Environment);
}

/// Every shipped scene of the lecture's (every program, each shading model, mirrors, glass,
/// every shadow technique), the specialised SPIR-V handed to the driver untranslated
/// (`ShaderPath::Passthrough`, `wgpu-passthrough`) against ash (the naga path against ash
/// is above; the draw records are found as the naga path's are).
#[test]
fn passthrough_images_equal_ash_images() {
    let _mine = own_messages();
    let mut passthrough = renderer_with(DrawData::Instanced, ShaderPath::Passthrough);
    assert_eq!(passthrough.shader_path(), ShaderPath::Passthrough);
    let scenes = shipped_scenes(Shipped::Lecture);
    let n = scenes.len();
    for (name, scene) in scenes {
        let p = render(&mut passthrough, &name, &scene);
        let ash = common::render_with(&scene, &RenderOptions::default());
        agreement(&p, &ash).check(&format!("{name}: passthrough vs ash"));
    }
    assert!(
        n >= common::scenes::shipped_at_least(Shipped::Lecture),
        "{n} scenes compared"
    );
}

/// The 4 built scenes of many objects, instanced against dynamic offsets and ash.
#[test]
fn instanced_images_equal_dynamic_offset_and_ash_images_of_many_objects() {
    let compared = instanced_agree(built_scenes(), true);
    assert_eq!(compared.len(), 4, "compared: {compared:?}");
}

#[test]
fn gpu_times_name_the_ash_backends_steps() {
    let _mine = own_messages();
    let mut wgpu = renderer(DrawData::Instanced);
    assert!(
        wgpu.missing_features().is_empty(),
        "lavapipe takes timestamps; lacking {:?}",
        wgpu.missing_features()
    );
    for (name, scene) in built_scenes().into_iter().take(2) {
        // Twice: the second frame is the kept one's.
        for frame in 0..2 {
            let w = render(&mut wgpu, &name, &scene);
            let ash = common::render_with(&scene, &RenderOptions::default());
            let names = |o: &RenderOutput| {
                o.stats
                    .gpu_ms
                    .iter()
                    .map(|(n, _)| n.clone())
                    .collect::<Vec<_>>()
            };
            assert_eq!(names(&w), names(&ash), "{name}, frame {frame}: step names");
            assert!(
                w.stats
                    .gpu_ms
                    .iter()
                    .all(|(_, ms)| ms.is_finite() && *ms >= 0.0),
                "{name}: {:?}",
                w.stats.gpu_ms
            );
            // The frame's steps shade 128 x 96 pixels on the CPU: well above a microsecond.
            let total: f64 = w.stats.gpu_ms.iter().map(|(_, ms)| ms).sum();
            assert!(total > 1e-3, "{name}: {:?}", w.stats.gpu_ms);
            println!("{name}, frame {frame}: {:?}", w.stats.gpu_ms);
        }
    }
}

#[test]
fn backend_cpu_time_excludes_the_plan() {
    let _mine = own_messages();
    let mut wgpu = renderer(DrawData::Instanced);
    let (name, scene) = built_scenes().remove(0);
    for _ in 0..2 {
        let w = render(&mut wgpu, &name, &scene);
        let label = |l: &str| {
            w.stats
                .cpu_ms
                .iter()
                .find(|(n, _)| n.starts_with(l))
                .unwrap_or_else(|| panic!("no {l:?} in {:?}", w.stats.cpu_ms))
                .1
        };
        let plan = label("plan");
        let backend = label("scene upload") + label("frame upload") + label("record");
        assert_eq!(w.stats.plan_ms, plan);
        assert!(
            (w.stats.backend_cpu_ms - backend).abs() < 1e-9,
            "{:?}",
            w.stats
        );
        assert!(w.stats.backend_cpu_ms > 0.0 && w.stats.backend_cpu_ms < label("frame (all"));
    }
}

/// Negative control: the capture above is live. A Vulkan call the validation layer
/// rejects (a buffer with no usage: VUID-VkBufferCreateInfo-usage-requiredbitmask), made
/// on the wgpu renderer's own device under wgpu, is logged by wgpu-hal and collected.
#[test]
fn an_invalid_vulkan_call_on_the_wgpu_device_is_caught() {
    let _mine = own_messages();
    let wgpu = renderer(DrawData::Instanced);
    // SAFETY: the raw device is wgpu's Vulkan device (the renderer opens only Vulkan), used
    // for one buffer that is destroyed before anything else runs on it.
    unsafe {
        let hal = wgpu
            .wgpu_device()
            .as_hal::<wgpu::hal::api::Vulkan>()
            .expect("a Vulkan device");
        let raw = hal.raw_device();
        let info = ash::vk::BufferCreateInfo::default()
            .size(256)
            .usage(ash::vk::BufferUsageFlags::empty());
        if let Ok(buffer) = raw.create_buffer(&info, None) {
            raw.destroy_buffer(buffer, None);
        }
    }
    let messages = take_messages();
    assert!(
        messages.iter().any(|m| m.contains("usage")),
        "the validation layer's message was not collected: {messages:?}"
    );
    println!("caught: {}", messages[0]);
}
