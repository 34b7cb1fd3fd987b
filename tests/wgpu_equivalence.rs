//! The wgpu backend draws the same image as the ash backend: for every shipped scene whose
//! steps it draws, and scenes built here for coverage (every BRDF, each shading model, each
//! light kind, map and pcf shadows, the forward steps at 4 samples; kd textures come
//! with spot.toml), at 128 x 96 both images agree within
//! 1/255 per channel on at least 99.9% of the pixels. Both run with the validation layer on
//! (and synchronisation validation), and any message fails the test. A scene the wgpu
//! backend lacks a step for is printed as skipped, naming the step.
#![cfg(feature = "wgpu")]

mod common;

use common::scenes::{shadow_stage, stage_light};
use senka::backend::Backend;
use senka::codes::{Brdf, Shading};
use senka::render::RenderOptions;
use senka::scene::{Overrides, Scene, ShadowTechnique};
use senka::wgpu_backend::WgpuRenderer;
use std::path::Path;
use std::sync::Mutex;

/// The validation layer's messages as wgpu-hal logs them (warnings and errors).
static MESSAGES: Mutex<Vec<String>> = Mutex::new(vec![]);

struct Collect;

impl log::Log for Collect {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn && m.target().starts_with("wgpu")
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            MESSAGES
                .lock()
                .unwrap()
                .push(format!("{}: {}", r.target(), r.args()));
        }
    }
    fn flush(&self) {}
}

fn take_messages() -> Vec<String> {
    std::mem::take(&mut *MESSAGES.lock().unwrap())
}

fn small(mut s: Scene) -> Scene {
    s.apply(&Overrides {
        width: Some(128),
        height: Some(96),
        ..Overrides::default()
    });
    s
}

/// What the test compared and skipped.
#[derive(Default)]
struct Tally {
    compared: Vec<String>,
    skipped: Vec<String>,
}

/// Renders `scene` on both backends and checks the agreement, or records the skip.
fn compare(wgpu: &mut WgpuRenderer, tally: &mut Tally, name: &str, scene: &Scene) {
    let options = RenderOptions::default();
    take_messages();
    let result = wgpu.render(scene, &options);
    let messages = take_messages();
    assert!(
        messages.is_empty(),
        "{name}: wgpu validation messages:\n{}",
        messages.join("\n")
    );
    let w = match result {
        Ok(out) => out,
        Err(e) if e.to_string().contains("the wgpu backend does not draw") => {
            println!("{name}: skipped ({e})");
            tally.skipped.push(name.into());
            return;
        }
        Err(e) => panic!("{name}: wgpu: {e}"),
    };
    let a = common::render_with(scene, &options);
    assert_eq!((w.width, w.height), (a.width, a.height), "{name}");
    let within = w
        .pixels
        .iter()
        .zip(&a.pixels)
        .filter(|(p, q)| p.iter().zip(q.iter()).all(|(x, y)| x.abs_diff(*y) <= 1))
        .count();
    let max = w
        .pixels
        .iter()
        .zip(&a.pixels)
        .flat_map(|(p, q)| p.iter().zip(q.iter()).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap_or(0);
    let share = within as f64 / w.pixels.len() as f64;
    println!(
        "{name}: compared, {within} of {} pixels within 1/255 ({:.3}%), max {max}/255",
        w.pixels.len(),
        100.0 * share
    );
    assert!(
        share >= 0.999,
        "{name}: only {:.3}% of pixels within 1/255 of ash",
        100.0 * share
    );
    tally.compared.push(name.into());
}

/// The coverage scenes: the shadow stage lit by each light kind unshadowed, with map and
/// with pcf shadows; and every BRDF under each shading model.
fn built_scenes() -> Vec<(String, Scene)> {
    let mut out = vec![];
    for kind in ["directional", "spot", "point"] {
        for shadow in [
            ShadowTechnique::None,
            ShadowTechnique::Map,
            ShadowTechnique::Pcf,
        ] {
            let mut s = shadow_stage(128, true);
            s.lights.push(stage_light(kind, shadow));
            out.push((format!("stage, {kind} light, shadows {shadow:?}"), small(s)));
        }
    }
    for &brdf in Brdf::ALL {
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            let mut s = shadow_stage(128, true);
            s.lights.push(stage_light("point", ShadowTechnique::Pcf));
            s.lights
                .push(stage_light("directional", ShadowTechnique::None));
            s.apply(&Overrides {
                brdf: Some(brdf),
                shading: Some(shading),
                ..Overrides::default()
            });
            out.push((format!("stage, {brdf:?} {shading:?}"), small(s)));
        }
    }
    // The forward steps (depth + ambient, lighting with depth EQUAL, encode of the
    // samples' mean): 4 samples take them, flat and Gouraud per pixel there.
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let mut s = shadow_stage(128, true);
        s.lights.push(stage_light("spot", ShadowTechnique::Pcf));
        s.lights.push(stage_light("point", ShadowTechnique::None));
        s.render.msaa = 4;
        s.apply(&Overrides {
            shading: Some(shading),
            ..Overrides::default()
        });
        out.push((format!("stage, 4 samples, {shading:?}"), small(s)));
    }
    out
}

#[test]
fn wgpu_images_equal_ash_images() {
    log::set_logger(&Collect).expect("the test's logger");
    log::set_max_level(log::LevelFilter::Warn);
    common::enable_sync_validation();
    let mut wgpu = WgpuRenderer::new(Some("llvmpipe"), true)
        .unwrap_or_else(|e| panic!("the wgpu tests need lavapipe and the validation layer: {e}"));
    println!(
        "wgpu adapter {}; lacks {:?}",
        wgpu.device_name(),
        wgpu.missing_features()
    );
    let mut tally = Tally::default();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    for path in common::scenes::shipped(&root) {
        let mut s = senka::scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        s.render.refraction = false;
        let name = path.strip_prefix(&root).unwrap().display().to_string();
        compare(&mut wgpu, &mut tally, &name, &small(s));
    }
    let shipped = tally.compared.len();
    for (name, s) in built_scenes() {
        compare(&mut wgpu, &mut tally, &name, &s);
    }
    println!(
        "compared {} scenes ({shipped} shipped), skipped {}: {:?}",
        tally.compared.len(),
        tally.skipped.len(),
        tally.skipped
    );
    // What the backend draws today: shadow_maps.toml, spot.toml and mcguire/glossy.toml of the shipped
    // scenes, and the 30 built ones.
    assert!(
        shipped >= 2,
        "shipped scenes compared: {:?}",
        tally.compared
    );
    assert!(
        tally.compared.len() >= 2 + 27,
        "compared: {:?}",
        tally.compared
    );
}
