//! The benchmark scenes (assets/scenes/bench/) hold what their names promise, load in
//! reasonable time, and render small on the ash backend with no validation message; the
//! 16-light scene, quick for the CPU reference, also matches it.

use crate::common;

use senka::scene::{Overrides, Scene, ShadowTechnique};
use std::path::Path;
use std::time::Instant;

fn load(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/scenes/bench")
        .join(name);
    let started = Instant::now();
    let scene = senka::scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    println!(
        "{name}: loaded in {:.0} ms",
        started.elapsed().as_secs_f64() * 1e3
    );
    scene
}

fn small(mut s: Scene) -> Scene {
    s.apply(&Overrides {
        width: Some(64),
        height: Some(36),
        ..Overrides::default()
    });
    s
}

fn triangles(s: &Scene) -> usize {
    s.objects.iter().map(|o| o.mesh.indices.len() / 3).sum()
}

fn shadows(s: &Scene) -> Vec<ShadowTechnique> {
    s.lights.iter().map(|l| l.shadow).collect()
}

/// Renders at 64x36 on ash (validation on) and checks that something was drawn: pixels
/// that differ from the background.
fn renders(name: &str, s: &Scene) {
    let out = common::render(&small(s.clone()));
    assert_eq!(out.pixels.len(), 64 * 36, "{name}");
    let first = out.pixels[0];
    let varied = out.pixels.iter().filter(|p| **p != first).count();
    assert!(varied > 64, "{name}: {varied} pixels differ from the first");
}

#[test]
fn lecture_is_the_default_scene_at_720p() {
    let s = load("lecture.toml");
    let default = senka::scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml"),
    )
    .unwrap();
    assert_eq!((s.render.width, s.render.height), (1280, 720));
    assert_eq!(s.objects.len(), default.objects.len());
    assert_eq!(triangles(&s), triangles(&default));
    assert_eq!(shadows(&s), shadows(&default));
    // The same image at the same size.
    let (a, b) = (common::render(&small(s)), common::render(&small(default)));
    assert_eq!(a.pixels, b.pixels);
}

#[test]
fn dragon_has_two_volume_lights_and_a_pcf_light() {
    let s = load("dragon.toml");
    assert_eq!(triangles(&s), 202_520 + 2, "the dragon and the floor");
    assert_eq!(
        shadows(&s),
        [
            ShadowTechnique::Volume,
            ShadowTechnique::Volume,
            ShadowTechnique::Pcf
        ]
    );
    assert_eq!((s.render.width, s.render.height), (1280, 720));
    renders("dragon.toml", &s);
    let v = load("dragon_volumes.toml");
    assert_eq!(triangles(&v), 202_520 + 2);
    renders("dragon_volumes.toml", &v);
}

#[test]
fn many_objects_has_4096_objects_each_with_its_own_transform_and_material() {
    let started = Instant::now();
    let s = load("many_objects.toml");
    let load_s = started.elapsed().as_secs_f64();
    assert!(s.objects.len() > 4096, "{}", s.objects.len());
    let mut materials: Vec<usize> = s.objects.iter().map(|o| o.material).collect();
    materials.sort();
    materials.dedup();
    assert_eq!(materials.len(), s.objects.len());
    let mut models: Vec<[u32; 16]> = s
        .objects
        .iter()
        .map(|o| o.model.to_cols_array().map(f32::to_bits))
        .collect();
    models.sort();
    models.dedup();
    assert_eq!(models.len(), s.objects.len());
    // A 900 KB file: parsing it is well under a second on a quiet machine; 20 s allows a
    // loaded one and still catches a quadratic loader.
    assert!(load_s < 20.0, "loading took {load_s:.1} s");
    renders("many_objects.toml", &s);
}

#[test]
fn many_lights_has_16_lights_over_a_full_screen_receiver_and_matches_the_reference() {
    let s = load("many_lights.toml");
    assert_eq!(s.lights.len(), 16);
    let s = small(s);
    // Every pixel sees a surface: the floor fills the image.
    let reference = senka::reference::render(&s);
    assert!(
        reference.color.iter().all(|c| c.max_element() > 0.0),
        "the floor fills the image"
    );
    common::compare::assert_matches_reference("many_lights.toml", &s, 2, 1_000, 0.3);
}
