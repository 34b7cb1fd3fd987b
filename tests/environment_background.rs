//! `background = "environment"` on the GPU backends (background.frag, the background section
//! of src/plan/environment.rs) held to the reference's `Environment::seen`: where no surface
//! is seen the camera's pixels show what a ray leaving the scene sees, a floor mirror shows
//! it along the reflected rays, and a glass pane is composited over it. Under a sky (its sun
//! disc in view and in the mirror) and under a small map this test writes (each texel
//! distinct, so its bilinear filter shows), ash and wgpu agree with the reference within
//! 2/255 at every pixel outside the reference's mask. The surfaces are Lambertian and the
//! mirror black, so that the split sum's specular error (tests/environment_gpu.rs) is not
//! what is measured here.
//!
//! Negative controls: the same GPU frames against the reference of the map turned by half a
//! texel, and of the sky with its sun moved by its radius, must fail the same bound.
//!
//! Validation and synchronisation validation on; any message fails.

use crate::common;

use common::compare::{check, compare, Bounds};
use senka::render::RenderOptions;
use senka::scene::Scene;

const TOLERANCE: u8 = 2;

fn scene_from(name: &str, text: &str) -> Scene {
    let dir = std::env::temp_dir().join(format!("senka-envbg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    senka::scene::load(&path).unwrap()
}

/// A white sphere, a glass pane and a black floor mirror under `environment`, seen from
/// above the mirror toward the horizon, 96 x 64.
fn stage(environment: &str) -> String {
    format!(
        r#"
[render]
width = 96
height = 64
background = "environment"
[camera]
position = [0.0, 1.5, 5.0]
target = [0.0, 0.6, 0.0]
fov_y_deg = 60.0
{environment}
[[material]]
name = "white"
brdf = "lambert"
ka = 0.0
kd = 0.8
[[material]]
name = "glass"
brdf = "lambert"
ka = 0.0
kd = 0.3
transmission = 0.6
[[material]]
name = "mirror"
brdf = "lambert"
ka = 0.0
kd = 0.0
ks = 1.0
mirror = true
[[object]]
primitive = "plane"
size = [8.0, 8.0]
material = "mirror"
[[object]]
primitive = "sphere"
segments = 32
rings = 16
scale = 0.6
translate = [1.2, 0.6, 0.0]
material = "white"
[[object]]
primitive = "plane"
size = [1.2, 1.2]
rotate_deg = [90.0, 0.0, 0.0]
translate = [-1.2, 0.8, 1.0]
material = "glass"
"#
    )
}

fn sky(sun_direction: [f32; 3]) -> String {
    format!(
        r#"[environment]
kind = "sky"
zenith = [0.1, 0.25, 0.55]
horizon = [0.5, 0.55, 0.6]
ground = [0.2, 0.16, 0.12]
sun_direction = {sun_direction:?}
sun_angular_radius_deg = 4.0
sun_radiance = [0.45, 0.4, 0.3]
"#
    )
}

/// A 24 x 12 map of distinct texels (a hash of each texel's index), so that every pixel's
/// value depends on which four texels it lies between and where.
fn write_map() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("senka-envbg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("texels.hdr");
    let (w, h) = (24, 12);
    common::write_hdr(&path, w, h, |u, v| {
        let i = ((v * h as f32) as u32) * w as u32 + (u * w as f32) as u32;
        let hash = |k: u32| ((i.wrapping_mul(2654435761).wrapping_add(k * 40503)) >> 8) % 1000;
        [0, 1, 2].map(|k| 0.1 + 0.8 * hash(k) as f32 / 1000.0)
    });
    path
}

fn map(path: &std::path::Path, rotate_deg: f32) -> String {
    format!(
        "[environment]\nkind = \"map\"\nfile = {:?}\nrotate_deg = {rotate_deg}\n",
        path.display().to_string()
    )
}

/// `scene` on both backends within [`TOLERANCE`] of its reference outside the mask, and the
/// same frames over it against `wrong`'s reference (the control) on at least `min_over`
/// pixels.
fn agrees_and_control_fails(name: &str, scene: &Scene, wrong: &Scene, min_over: usize) {
    let reference = senka::reference::render(scene);
    let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
    let control = senka::reference::render(wrong);
    let control_codes = control.encode(wrong.render.tonemap, wrong.render.encoding);
    let bounds = Bounds {
        tolerance: TOLERANCE,
        // Measured: 2,546 (the mirror, the sphere, the pane), 10.4% masked.
        min_surface: 2000,
        max_masked: 0.15,
    };
    common::each_gpu_backend(|b, messages| {
        let out = b.render(scene, &RenderOptions::default()).unwrap();
        let what = format!("{name} on {}", b.name());
        let c = check(&what, &out, &reference, &expected, bounds).unwrap_or_else(|e| panic!("{e}"));
        println!("{what}: {c}");
        assert!(
            c.background > 2500,
            "{what}: {} background px",
            c.background
        );
        let wrong = compare(&out, &control, &control_codes, TOLERANCE);
        println!("{what} against the control: {wrong}");
        assert!(
            wrong.over >= min_over,
            "{what}: the control passed ({wrong})"
        );
        messages(&what);
    });
}

#[test]
fn the_sky_behind_the_scene_in_the_mirror_and_through_glass_is_the_references() {
    // 10 degrees up, ahead: in view and, mirrored, in the floor.
    let sun = [0.15, 0.18, -1.0];
    let scene = scene_from("sky", &stage(&sky(sun)));
    // Moved by its radius (4 degrees) to the right.
    let moved = scene_from("sky-moved", &stage(&sky([0.22, 0.18, -1.0])));
    // The two crescents the disc (radius some 4 px) leaves and covers: 76 px measured.
    agrees_and_control_fails("sky background", &scene, &moved, 40);
}

#[test]
fn a_map_behind_the_scene_in_the_mirror_and_through_glass_is_the_references() {
    let path = write_map();
    let scene = scene_from("map", &stage(&map(&path, 30.0)));
    // Half a texel (360 / 24 / 2 degrees) further.
    let turned = scene_from("map-turned", &stage(&map(&path, 30.0 + 7.5)));
    // Every background and mirror pixel: 5,336 px measured.
    agrees_and_control_fails("map background", &scene, &turned, 2500);
}
